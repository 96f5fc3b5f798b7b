// The overlay's cost per frame at HD input sizes (docs/detector.md: Working size): OverlayStage
// (the video panel with its marks beside the OSMesa 3-D panel) and the MP4
// encode of its image, at the input's size (max height 0, what track did
// before --overlay-height) and at the default bound of 540 rows.
// Run: ./build/release/bench/overlay_bench
// Process CPU time is measured (llvmpipe and x264 use threads of their own).
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <string>

#include "core/mocap/asf_amc.h"
#include "pipeline/sinks.h"
#include "pipeline/video_pipeline.h"
#include "pipeline/video_writer.h"
#include "render/osmesa_context.h"

namespace hgpt::pipeline {
namespace {

HierarchicalModelSet Models() {
  HierarchicalModelSet models;
  models.skeleton = ReadAsf(std::string(HGPT_SOURCE_DIR) + "/assets/mocap/cmu/35.asf");
  return models;
}

// A frame of the given size with a person-sized detection and a started
// estimate, as the overlay stage gets it after the track stage.
TrackedFrame Frame(const HierarchicalModelSet& models, int width, int height) {
  TrackedFrame f;
  f.detection.image = cv::Mat(height, width, CV_8UC3, cv::Scalar(90, 110, 120));
  cv::randu(f.detection.image(cv::Rect(0, 0, width, height / 8)), cv::Scalar::all(0), cv::Scalar::all(255));
  FrameObservation& obs = f.detection.observation;
  obs.points_px = ZeroTrackedPoints();
  const double cx = 0.5 * width, cy = 0.5 * height, h = 0.35 * height;
  const Vec2 where[kNumTrackedPoints] = {Vec2(cx, cy - h), Vec2(cx - 0.3 * h, cy), Vec2(cx + 0.3 * h, cy),
                                         Vec2(cx - 0.2 * h, cy + h), Vec2(cx + 0.2 * h, cy + h), Vec2(cx, cy)};
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    obs.visible[j] = true;
    obs.points_px[j] = where[j];
  }
  vision::DetectorReport& r = f.detection.report;
  r.status = vision::DetectionStatus::kOk;
  r.num_blobs = 1;
  r.centroid_px = cv::Point2d(cx, cy);
  cv::ellipse2Poly(cv::Point(static_cast<int>(cx), static_cast<int>(cy)),
                   cv::Size(static_cast<int>(0.3 * h), static_cast<int>(h)), 0, 0, 360, 1, r.contour);
  f.estimate.started = true;
  f.estimate.view = {90.0, 10.0};
  f.estimate.scale_px_per_m = 0.7 * h;
  f.pose = models.skeleton.ForwardKinematics(VecX::Zero(models.skeleton.NumChannels()));
  return f;
}

// {input height (16:9), overlay max height}
void BM_OverlayStage(benchmark::State& state) {
  ConfigureMallocForSoftwareRendering();
  const HierarchicalModelSet models = Models();
  const int height = static_cast<int>(state.range(0));
  const TrackedFrame frame = Frame(models, height * 16 / 9, height);
  StageTiming timing{"overlay"};
  OverlayStage stage(models, true, &timing, static_cast<int>(state.range(1)));
  for (int i = 0; i < 3; ++i) stage.Process(frame);  // llvmpipe compiles its shaders on first use
  cv::Size composed;
  for (auto _ : state) {
    TrackedFrame out = stage.Process(frame);
    composed = out.composed.size();
    benchmark::DoNotOptimize(out.composed.data);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["width"] = composed.width;
  state.counters["height"] = composed.height;
}
BENCHMARK(BM_OverlayStage)
    ->Args({1080, 0})
    ->Args({1080, 540})
    ->Args({720, 0})
    ->Args({720, 540})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The overlay image of {input height, max height} through the MP4 writer.
void BM_OverlayEncode(benchmark::State& state) {
  ConfigureMallocForSoftwareRendering();
  const HierarchicalModelSet models = Models();
  const int height = static_cast<int>(state.range(0));
  StageTiming timing{"overlay"};
  OverlayStage stage(models, true, &timing, static_cast<int>(state.range(1)));
  const cv::Mat image = stage.Process(Frame(models, height * 16 / 9, height)).composed;
  const std::string path =
      (std::filesystem::temp_directory_path() / ("hgpt_overlay_bench_" + std::to_string(state.range(1)) + ".mp4"))
          .string();
  Mp4Writer writer(path, 30.0);
  cv::Mat noisy = image.clone();
  int i = 0;
  for (auto _ : state) {
    // A moving band so that frames differ, as a tracked video's do.
    state.PauseTiming();
    image.copyTo(noisy);
    cv::rectangle(noisy, cv::Rect((i * 7) % std::max(1, image.cols - 64), image.rows / 2, 64, 64),
                  cv::Scalar(20, 200, 40), cv::FILLED);
    ++i;
    state.ResumeTiming();
    writer.Write(noisy);
  }
  writer.Close();
  std::filesystem::remove(path);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["width"] = image.cols;
  state.counters["height"] = image.rows;
}
BENCHMARK(BM_OverlayEncode)
    ->Args({1080, 0})
    ->Args({1080, 540})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace hgpt::pipeline

BENCHMARK_MAIN();
