// Particle-filter step time (docs/design.md 4): hierarchical and baseline trackers on
// a model set learned from CMU 35_01 at 30 fps (a ring of 12 views), for
// N = 100, 1000, 10000 particles, on every core.
#include <benchmark/benchmark.h>

#include <memory>

#include "core/eval/synthetic.h"
#include "core/mocap/asf_amc.h"
#include "core/tracking/tracker.h"

namespace hgpt {
namespace {

struct Fixture {
  HierarchicalModelSet models;
  SyntheticClip clip;
};

const Fixture& Get() {
  static const Fixture* f = [] {
    auto* fx = new Fixture;
    const Skeleton sk = ReadAsf(HGPT_DATA_DIR "/mocap/cmu/35.asf");
    const Motion walk = ReadAmc(HGPT_DATA_DIR "/mocap/cmu/35_01.amc", sk);
    ModelSetOptions o;
    o.grid.theta_step_deg = 30.0;
    o.grid.phi_min_deg = o.grid.phi_max_deg = 0.0;
    o.full_gpdm.minimize.max_iterations = 100;
    o.view_gpdm.minimize.max_iterations = 50;
    fx->models = TrainModelSet({{"35_01", walk}}, o);
    SyntheticOptions so;
    so.view = {150.0, 0.0};
    so.noise_px = 2.0;
    fx->clip = MakeSyntheticClip(Subsample(walk, 30.0), 0, 60, so);
    return fx;
  }();
  return *f;
}

void BM_TrackerStep(benchmark::State& state, TrackerKind kind) {
  const Fixture& f = Get();
  TrackerOptions o;
  o.num_particles = static_cast<int>(state.range(0));
  o.initial_view = {150.0, 0.0};
  std::unique_ptr<Tracker> tracker = MakeTracker(kind, f.models, o);
  size_t i = 0;
  for (auto _ : state) {
    const PoseEstimate e = tracker->Step(f.clip.observations.frames[i % f.clip.observations.frames.size()]);
    benchmark::DoNotOptimize(e.y_all.data());
    ++i;
  }
  state.counters["particles/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * o.num_particles, benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_TrackerStep, hierarchical, TrackerKind::kHierarchical)
    ->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_TrackerStep, baseline, TrackerKind::kBaseline)
    ->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace hgpt

BENCHMARK_MAIN();
