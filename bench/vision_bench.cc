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
// limbs swinging with `phase`; with `scale`, every length times it (the same
// scene on a larger background).
cv::Mat SceneFrame(const cv::Mat& background, double x, double phase, cv::RNG& rng, double scale = 1.0) {
  cv::Mat frame = background.clone();
  const cv::Scalar color(40, 40, 100);
  const auto px = [scale](double v) { return static_cast<int>(v * scale); };
  const cv::Point hip(px(x), px(250));
  const double h = 340 * scale, top = hip.y - 0.47 * h;
  cv::circle(frame, {hip.x, static_cast<int>(top + 0.065 * h)}, static_cast<int>(0.065 * h), color, cv::FILLED);
  cv::ellipse(frame, {hip.x, static_cast<int>(top + 0.32 * h)}, {px(34), px(58)}, 0, 0, 360, color, cv::FILLED);
  const double swing = 25.0 * std::sin(phase) * CV_PI / 180.0;
  for (int side : {-1, 1}) {
    const cv::Point shoulder(hip.x + side * px(30), static_cast<int>(top + 0.19 * h));
    const double arm = side * (0.6 + swing);
    cv::line(frame, shoulder, shoulder + cv::Point(px(122 * std::sin(arm)), px(122 * std::cos(arm))), color, px(17));
    const cv::Point joint(hip.x + side * px(17), hip.y);
    const double leg = side * swing;
    cv::line(frame, joint, joint + cv::Point(px(168 * std::sin(leg)), px(168 * std::cos(leg))), color, px(24));
  }
  cv::Mat noise(frame.size(), CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(6));
  frame += noise;
  return frame;
}

// Background subtraction + silhouette + star skeleton + labels per 640x480
// frame (MOG2 or KNN), after a 30-frame warm-up; the second argument is the
// background model's height bound in rows (background_height_px; 0: the
// working size).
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
  options.background_height_px = static_cast<int>(state.range(1));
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
BENCHMARK(BM_DetectorFrame640x480)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 240})
    ->Args({1, 240})
    ->Unit(benchmark::kMillisecond);

// The same per 1920x1080 frame (the 640x480 scene drawn 2.25 times as
// large on a 1920x1080 background), at the working height of the first
// argument and the background model's height bound of the second
// (docs/detector.md: Working size; 0 and 0: the full frame, as before both).
void BM_DetectorFrame1080p(benchmark::State& state) {
  cv::RNG rng(7);
  cv::Mat background(1080, 1920, CV_8UC3);
  rng.fill(background, cv::RNG::UNIFORM, cv::Scalar::all(60), cv::Scalar::all(200));
  cv::GaussianBlur(background, background, cv::Size(0, 0), 3.0 * 2.25);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 16; ++i) frames.push_back(SceneFrame(background, 150 + 20 * i, 0.6 * i, rng, 2.25));
  hgpt::vision::DetectorOptions options;
  options.working_height_px = static_cast<int>(state.range(0));
  options.background_height_px = static_cast<int>(state.range(1));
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
}
BENCHMARK(BM_DetectorFrame1080p)->Args({0, 0})->Args({480, 0})->Args({480, 240})->Unit(benchmark::kMillisecond);

// Each part of BM_DetectorFrame640x480 (MOG2) alone, on the same frames, to
// see where a frame's time goes (docs/detector.md: Working size): 0 the
// background model with exposure compensation, 1 without it, 2 cleaning,
// 3 blobs, 4 the report (silhouette), 5 the target's colour histogram,
// 6 the star skeleton, 7 the labels.
void BM_DetectorPart640x480(benchmark::State& state) {
  namespace v = hgpt::vision;
  cv::RNG rng(7);
  cv::Mat background(480, 640, CV_8UC3);
  rng.fill(background, cv::RNG::UNIFORM, cv::Scalar::all(60), cv::Scalar::all(200));
  cv::GaussianBlur(background, background, cv::Size(0, 0), 3.0);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 32; ++i) frames.push_back(SceneFrame(background, 150 + 10 * i, 0.3 * i, rng));
  v::DetectorOptions options;
  options.compensate_exposure = state.range(0) != 1;
  v::BackgroundModel model(options);
  for (int i = 0; i < options.warmup_frames; ++i) model.Learn(background);
  // Every part's input, once per frame.
  std::vector<cv::Mat> raw, clean, kept;
  std::vector<std::vector<v::Blob>> blobs;
  std::vector<v::DetectorReport> reports;
  for (const cv::Mat& f : frames) {
    raw.push_back(model.Apply(f).raw_mask);
    clean.push_back(v::CleanForeground(raw.back(), options));
    kept.emplace_back();
    blobs.push_back(v::FindBlobs(clean.back(), options, &kept.back()));
    reports.push_back(v::SelectPersonBlob(clean.back(), options));
    reports.back().peaks = v::StarSkeletonPeaks(reports.back().contour, reports.back().centroid_px,
                                                reports.back().blob_box.height, options);
  }
  v::ExtremityLabeller labeller(options);
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % frames.size();
    switch (state.range(0)) {
      case 0:
      case 1: benchmark::DoNotOptimize(model.Apply(frames[k]).raw_mask.data); break;
      case 2: benchmark::DoNotOptimize(v::CleanForeground(raw[k], options).data); break;
      case 3: {
        cv::Mat out;
        benchmark::DoNotOptimize(v::FindBlobs(clean[k], options, &out).size());
        break;
      }
      case 4: benchmark::DoNotOptimize(v::ReportForBlob(clean[k], blobs[k], 0, kept[k], options).silhouette.data); break;
      case 5: benchmark::DoNotOptimize(v::BlobColourHistogram(frames[k], blobs[k][0]).data); break;
      case 6:
        benchmark::DoNotOptimize(v::StarSkeletonPeaks(reports[k].contour, reports[k].centroid_px,
                                                      reports[k].blob_box.height, options).size());
        break;
      default: {
        hgpt::FrameObservation o;
        labeller.Label(reports[k], &o);
        benchmark::DoNotOptimize(o.points_px[0]);
      }
    }
  }
  static const char* const kNames[] = {"background", "background, no exposure", "clean", "blobs",
                                       "report",     "histogram",               "star",  "labels"};
  state.SetLabel(kNames[state.range(0)]);
}
BENCHMARK(BM_DetectorPart640x480)->DenseRange(0, 7)->Unit(benchmark::kMicrosecond);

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
