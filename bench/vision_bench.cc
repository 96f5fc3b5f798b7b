// Benchmarks of the vision module. Other blocks may be added to this file on
// other branches; keep each in its own section.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <thread>
#include <vector>

#include "vision/bounded_queue.h"
#include "vision/silhouette_detector.h"

// ===========================================================================
// vision: detector and pipeline hand-off (branch vision)
// ===========================================================================
namespace {

// A 640x480 frame: textured static background, a stick figure at `x` with
// limbs swinging with `phase`.
cv::Mat SceneFrame(const cv::Mat& background, double x, double phase, cv::RNG& rng) {
  cv::Mat frame = background.clone();
  const cv::Scalar color(40, 40, 100);
  const cv::Point hip(static_cast<int>(x), 250);
  const double h = 340, top = hip.y - 0.47 * h;
  cv::circle(frame, {hip.x, static_cast<int>(top + 0.065 * h)}, static_cast<int>(0.065 * h), color, cv::FILLED);
  cv::ellipse(frame, {hip.x, static_cast<int>(top + 0.32 * h)}, {34, 58}, 0, 0, 360, color, cv::FILLED);
  const double swing = 25.0 * std::sin(phase) * CV_PI / 180.0;
  for (int side : {-1, 1}) {
    const cv::Point shoulder(hip.x + side * 30, static_cast<int>(top + 0.19 * h));
    const double arm = side * (0.6 + swing);
    cv::line(frame, shoulder, shoulder + cv::Point(static_cast<int>(122 * std::sin(arm)), static_cast<int>(122 * std::cos(arm))),
             color, 17);
    const cv::Point joint(hip.x + side * 17, hip.y);
    const double leg = side * swing;
    cv::line(frame, joint, joint + cv::Point(static_cast<int>(168 * std::sin(leg)), static_cast<int>(168 * std::cos(leg))),
             color, 24);
  }
  cv::Mat noise(frame.size(), CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(6));
  frame += noise;
  return frame;
}

// Background subtraction + silhouette + star skeleton + labels per 640x480
// frame (MOG2 or KNN), after a 30-frame warm-up.
void BM_DetectorFrame640x480(benchmark::State& state) {
  cv::RNG rng(7);
  cv::Mat background(480, 640, CV_8UC3);
  rng.fill(background, cv::RNG::UNIFORM, cv::Scalar::all(60), cv::Scalar::all(200));
  cv::GaussianBlur(background, background, cv::Size(0, 0), 3.0);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 32; ++i) frames.push_back(SceneFrame(background, 150 + 10 * i, 0.3 * i, rng));
  hgpt::vision::DetectorOptions options;
  options.background_method =
      state.range(0) == 0 ? hgpt::vision::BackgroundMethod::kMog2 : hgpt::vision::BackgroundMethod::kKnn;
  hgpt::vision::SilhouetteDetector detector(options);
  for (int i = 0; i < options.warmup_frames; ++i) detector.LearnBackground(background);
  size_t i = 0;
  int found = 0;
  for (auto _ : state) {
    const hgpt::vision::Detection d = detector.Detect(frames[i++ % frames.size()]);
    found += d.observation.visible[0] ? 1 : 0;
    benchmark::DoNotOptimize(d.observation.points_px[0]);
  }
  state.counters["head_found"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
  state.SetLabel(state.range(0) == 0 ? "MOG2" : "KNN");
}
BENCHMARK(BM_DetectorFrame640x480)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same per 1920x1080 frame (the 640x480 scene scaled up, fresh noise),
// at the working height of the argument (docs/detector.md: Working size;
// 0: the full frame, as before the working size).
void BM_DetectorFrame1080p(benchmark::State& state) {
  cv::RNG rng(7);
  cv::Mat background(480, 640, CV_8UC3);
  rng.fill(background, cv::RNG::UNIFORM, cv::Scalar::all(60), cv::Scalar::all(200));
  cv::GaussianBlur(background, background, cv::Size(0, 0), 3.0);
  const cv::Size full(1920, 1080);
  const auto upscaled = [&](const cv::Mat& frame) {
    cv::Mat out, noise(full, CV_8UC3);
    cv::resize(frame, out, full, 0, 0, cv::INTER_LINEAR);
    rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(4));
    return cv::Mat(out + noise);
  };
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 16; ++i) frames.push_back(upscaled(SceneFrame(background, 150 + 20 * i, 0.6 * i, rng)));
  hgpt::vision::DetectorOptions options;
  options.working_height_px = static_cast<int>(state.range(0));
  hgpt::vision::SilhouetteDetector detector(options);
  cv::Mat plate;
  cv::resize(background, plate, full, 0, 0, cv::INTER_LINEAR);
  detector.SeedBackground(plate);
  size_t i = 0;
  int found = 0;
  for (auto _ : state) {
    const hgpt::vision::Detection d = detector.Detect(frames[i++ % frames.size()]);
    found += d.observation.visible[0] ? 1 : 0;
    benchmark::DoNotOptimize(d.observation.points_px[0]);
  }
  state.counters["head_found"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DetectorFrame1080p)->Arg(0)->Arg(480)->Unit(benchmark::kMillisecond);

// The star skeleton and labelling alone, on a clean mask (DetectInMask).
void BM_DetectInMask640x480(benchmark::State& state) {
  cv::RNG rng(8);
  const cv::Mat black = cv::Mat::zeros(480, 640, CV_8UC3);
  cv::Mat frame = SceneFrame(black, 320, 0.5, rng), mask;
  cv::cvtColor(frame, mask, cv::COLOR_BGR2GRAY);
  cv::threshold(mask, mask, 20, 255, cv::THRESH_BINARY);
  hgpt::vision::SilhouetteDetector detector;
  for (auto _ : state) {
    const hgpt::vision::Detection d = detector.DetectInMask(mask);
    benchmark::DoNotOptimize(d.observation.points_px[0]);
  }
}
BENCHMARK(BM_DetectInMask640x480)->Unit(benchmark::kMillisecond);

// Items per second handed from a producer thread to a consumer thread
// through one BoundedQueue of the given capacity.
void BM_QueueHandOff(benchmark::State& state) {
  const size_t capacity = static_cast<size_t>(state.range(0));
  constexpr int kItems = 100000;
  for (auto _ : state) {
    hgpt::vision::BoundedQueue<int64_t> queue(capacity);
    std::thread producer([&] {
      for (int i = 0; i < kItems; ++i) queue.Push(i);
      queue.Close();
    });
    int64_t sum = 0;
    while (auto v = queue.Pop()) sum += *v;
    producer.join();
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kItems);
}
BENCHMARK(BM_QueueHandOff)->Arg(4)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
// ===========================================================================
// end of the vision block
// ===========================================================================

BENCHMARK_MAIN();
