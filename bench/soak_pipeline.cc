// Soak: the whole pipeline (source -> detector -> tracker -> track-file sinks)
// for a long run, with the resident memory printed as it goes. The frames are
// a synthetic walk (core/eval/synthetic.h) replayed with ever-increasing
// frame numbers, so nothing is held in memory but the clip itself; the track
// files are written to a folder as `track` writes them. Memory must stay flat
// after the warm-up: nothing per frame may be kept beyond what a sink needs.
//
//   soak_pipeline [--frames N] [--out DIR] [--particles N] [--every N]
//
// Prints one line per --every frames: frames, VmRSS (MiB), frames/s; and at
// the end the growth of VmRSS from the first report after warm-up (10 % of
// the run) to the end. Exit 1 when it grew by more than 16 MiB.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/eval/synthetic.h"
#include "core/mocap/asf_amc.h"
#include "core/tracking/model_set.h"
#include "pipeline/sinks.h"
#include "pipeline/video_pipeline.h"

namespace {

using namespace hgpt;

double RssMiB() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024.0;
  }
  return -1.0;
}

// Image-less frames 0, 1, 2, ... up to a count.
class CountingSource : public vision::FrameSource {
 public:
  CountingSource(int64_t frames, double fps) : frames_(frames), fps_(fps) {}
  vision::FrameStatus Read(vision::VideoFrame* frame) override {
    if (next_ >= frames_) return vision::FrameStatus::kEndOfStream;
    frame->frame_index = static_cast<uint64_t>(next_);
    frame->time_ns = static_cast<int64_t>(static_cast<double>(next_) * 1e9 / fps_);
    frame->status = vision::FrameStatus::kOk;
    frame->image.release();
    ++next_;
    return vision::FrameStatus::kOk;
  }
  vision::FrameSourceInfo Info() const override { return {fps_, {640, 480}, frames_}; }
  std::string Description() const override { return "soak"; }

 private:
  int64_t frames_;
  double fps_;
  int64_t next_ = 0;
};

// The clip's observations, replayed: frame n shows clip frame n mod length.
class ReplayDetector : public vision::Detector {
 public:
  explicit ReplayDetector(const ObservationSequence& clip) : clip_(clip) {}
  vision::Detection Process(vision::VideoFrame frame) override {
    vision::Detection d;
    d.observation = clip_.frames[frame.frame_index % clip_.frames.size()];
    d.observation.frame_index = frame.frame_index;
    d.observation.time_ns = frame.time_ns;
    d.report.status = vision::DetectionStatus::kGiven;
    return d;
  }
  void Reset() override {}
  std::string Name() const override { return "replay"; }

 private:
  const ObservationSequence& clip_;
};

}  // namespace

int main(int argc, char** argv) {
  int64_t frames = 100000;
  int64_t every = 10000;
  int particles = 100;
  std::string out = "build/soak";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      std::printf("soak_pipeline [--frames N] [--out DIR] [--particles N] [--every N]\n"
                  "Runs the pipeline over N synthetic frames writing the track files to DIR and prints\n"
                  "the resident memory every N frames; exit 1 if it grew by > 16 MiB after warm-up.\n");
      return 0;
    } else if (a == "--frames" && has_value) {
      frames = std::atoll(argv[++i]);
    } else if (a == "--every" && has_value) {
      every = std::atoll(argv[++i]);
    } else if (a == "--particles" && has_value) {
      particles = std::atoi(argv[++i]);
    } else if (a == "--out" && has_value) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "soak_pipeline: unknown or incomplete option %s (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (frames < 1 || every < 1 || particles < 1) {
    std::fprintf(stderr, "soak_pipeline: --frames, --every and --particles must be >= 1\n");
    return 2;
  }
  const std::string assets = std::string(HGPT_SOURCE_DIR) + "/assets/mocap/cmu/";
  const Skeleton skeleton = ReadAsf(assets + "35.asf");
  const Motion walk = Subsample(ReadAmc(assets + "35_01.amc", skeleton), 30.0);
  ModelSetOptions mo;
  mo.grid.theta_step_deg = 45.0;
  mo.grid.phi_min_deg = mo.grid.phi_max_deg = 0.0;
  mo.full_gpdm.minimize.max_iterations = 60;
  mo.view_gpdm.minimize.max_iterations = 30;
  mo.lift.num_restarts = 1;
  mo.lift.minimize.max_iterations = 40;
  const HierarchicalModelSet models = TrainModelSet({{"35_01", walk}}, mo);
  SyntheticOptions so;
  so.view = {90.0, 0.0};
  so.noise_px = 1.0;
  const SyntheticClip clip = MakeSyntheticClip(walk, 0, 90, so);

  std::filesystem::create_directories(out);
  pipeline::TrackFileSink files(pipeline::TrackFilePaths::WithPrefix(out + "/soak"), models, 30.0, "hierarchical");
  pipeline::VideoTrackOptions vo;
  vo.tracker.num_particles = particles;
  vo.tracker.initial_view = {90.0, 0.0};
  vo.tracker.max_threads = 2;
  vo.keep_frames = false;  // as `track` runs
  CountingSource source(frames, 30.0);
  ReplayDetector detector(clip.observations);
  pipeline::VideoTrackResult result;
  const int64_t warm = std::max<int64_t>(every, frames / 10);
  double rss_after_warmup = -1.0, rss_peak = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  std::printf("%10s %10s %10s\n", "frames", "VmRSS_MiB", "frames/s");
  pipeline::RunVideoTrackingInto(source, &detector, models, vo, {&files}, &result, nullptr,
                                 [&](const ProgressEvent& e) {
                                   if (e.done == 0 || e.done % every != 0) return;
                                   const double rss = RssMiB();
                                   rss_peak = std::max(rss_peak, rss);
                                   if (e.done >= warm && rss_after_warmup < 0.0) rss_after_warmup = rss;
                                   const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                                   std::printf("%10lld %10.1f %10.0f\n", static_cast<long long>(e.done), rss,
                                               static_cast<double>(e.done) / s);
                                   std::fflush(stdout);
                                 });
  const double rss_end = RssMiB();
  const double growth = rss_after_warmup < 0.0 ? 0.0 : rss_end - rss_after_warmup;
  std::printf("frames %lld, VmRSS after warm-up %.1f MiB, at the end %.1f MiB (growth %.1f MiB), peak %.1f MiB\n",
              static_cast<long long>(result.frames_written), rss_after_warmup, rss_end, growth, rss_peak);
  return growth > 16.0 ? 1 : 0;
}
