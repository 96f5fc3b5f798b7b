#include "pipeline/video_pipeline.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>

#include "core/common/error.h"
#include "pipeline/reprojection.h"
#include "render/camera.h"
#include "render/overlay.h"
#include "vision/overlay.h"
#include "vision/silhouette_detector.h"

namespace hgpt::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void Count(StageTiming* timing, Clock::time_point t0) {
  timing->total_ms += MsSince(t0);
  ++timing->frames;
}

// Keeps the records and detections (without images) in a VideoTrackResult.
class ResultSink : public FrameSink {
 public:
  ResultSink(VideoTrackResult* result, bool keep_frames) : result_(result), keep_frames_(keep_frames) {}
  void Write(const TrackedFrame& f) override {
    ++result_->frames_written;
    ++result_->detection_counts[vision::DetectionStatusName(f.detection.report.status)];
    result_->any_started = result_->any_started || f.estimate.started;
    if (f.estimate.started) {
      ++started_;
      result_->mean_ess += (f.estimate.ess - result_->mean_ess) / static_cast<double>(started_);
    }
    result_->resampled_frames += f.estimate.resampled ? 1 : 0;
    if (!keep_frames_) return;
    result_->frames.push_back(ToTrackRecord(f));
    vision::Detection light = f.detection;
    light.image.release();
    light.report.foreground.release();
    light.report.silhouette.release();
    result_->detections.push_back(std::move(light));
  }
  void Close() override {}

 private:
  VideoTrackResult* result_;
  bool keep_frames_;
  int64_t started_ = 0;
};

}  // namespace

vision::Detection DetectStage::Process(vision::VideoFrame frame) {
  const auto t0 = Clock::now();
  vision::Detection d = detector_->Process(std::move(frame));
  Count(timing_, t0);
  return d;
}

TrackedFrame TrackStage::Process(vision::Detection d) {
  const auto t0 = Clock::now();
  TrackedFrame f;
  f.estimate = tracker_->Step(d.observation);
  f.track_ms = MsSince(t0);
  f.pose = ReconstructPose(models_, f.estimate.y_all);
  f.detection = std::move(d);
  timing_->total_ms += f.track_ms;
  ++timing_->frames;
  return f;
}

OverlayStage::OverlayStage(const HierarchicalModelSet& models, bool enabled, StageTiming* timing)
    : models_(models), enabled_(enabled), timing_(timing), topology_(TopologyFromSkeleton(models.skeleton)) {}

OverlayStage::~OverlayStage() = default;

TrackedFrame OverlayStage::Process(TrackedFrame f) {
  if (!enabled_ || f.detection.image.empty()) return f;
  const auto t0 = Clock::now();
  cv::Mat left = f.detection.image.clone();
  vision::DrawDetection(left, f.detection);
  if (!renderer_) {
    BodyRendererOptions ro;
    ro.msaa_samples = 0;  // a preview panel: speed over smooth edges
    renderer_ = std::make_unique<BodyRenderer>(ro);
  }
  const Camera cam = MakeLookAtCamera(Vec3(2.4, 1.6, 3.0), Vec3(0, 0.9, 0), left.cols, left.rows, 45.0);
  SideBySideOptions so;
  so.left_title = "video: detections + reprojected estimate";
  so.right_title = "3-D estimate";
  if (!f.estimate.started) {
    // Nothing to show until the filter starts (the background is still
    // being learned, or the person is not in view yet).
    cv::Mat right = renderer_->Render(BodyDrawList{}, cam);
    cv::putText(right, "waiting for the person", cv::Point(16, right.rows / 2), cv::FONT_HERSHEY_SIMPLEX, 0.8,
                cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    f.composed = ComposeSideBySide(left, right, so);
    Count(timing_, t0);
    return f;
  }
  DrawEstimate(f.detection, f.estimate, f.pose, &left);
  SkeletonPose standing = f.pose;
  // The heading-frame pose has the pelvis at the origin: stand it on the
  // renderer's ground plane (y = 0) at the training pelvis height.
  const Vec3 lift(0.0, models_.PelvisHeightM(), 0.0);
  for (auto& q : standing.position_m) q += lift;
  for (auto& q : standing.tip_m) q += lift;
  cv::Mat right = renderer_->Render(BuildBodyDrawList(standing, topology_), cam);
  if (models_.NumMotions() > 1) {
    // The motion posterior (docs/method.md: Several motions), most probable first.
    std::string text = "motion";
    std::vector<int> order(models_.NumMotions());
    for (int m = 0; m < models_.NumMotions(); ++m) order[m] = m;
    const std::vector<double>& p = f.estimate.motion_posterior;
    const auto weight = [&](int m) { return m < static_cast<int>(p.size()) ? p[m] : 0.0; };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return weight(a) > weight(b); });
    for (int m : order) {
      char item[96];
      std::snprintf(item, sizeof item, " %s %.2f", models_.MotionModels(m).motion_label.c_str(), weight(m));
      text += item;
    }
    cv::putText(right, text, cv::Point(16, right.rows - 20), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 4,
                cv::LINE_AA);
    cv::putText(right, text, cv::Point(16, right.rows - 20), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255),
                1, cv::LINE_AA);
  }
  f.composed = ComposeSideBySide(left, right, so);
  Count(timing_, t0);
  return f;
}

void WriteStage::Process(TrackedFrame f) {
  const auto t0 = Clock::now();
  for (FrameSink* s : sinks_) s->Write(f);
  Count(timing_, t0);
  if (*progress_) (*progress_)({"tracking", timing_->frames, expected_, f.estimate.ess, "ess"});
}

void WriteStage::Finish() {
  std::exception_ptr first;
  for (FrameSink* s : sinks_) {
    try {
      s->Close();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

bool VideoTrackOptions::Check(std::string* error) const {
  std::string sub;
  if (!tracker.Check(&sub)) {
    if (error) *error = "tracker." + sub;
    return false;
  }
  if (!detector.Check(&sub)) {
    if (error) *error = "detector." + sub;
    return false;
  }
  if (queue_capacity <= 0) {
    if (error) *error = "queue_capacity must be > 0 (got " + std::to_string(queue_capacity) + ")";
    return false;
  }
  return true;
}

void RunVideoTrackingInto(vision::FrameSource& source, vision::Detector* detector,
                          const HierarchicalModelSet& models, const VideoTrackOptions& options,
                          const std::vector<FrameSink*>& sinks, VideoTrackResult* result_out,
                          const std::atomic<bool>* stop, const ProgressCallback& progress) {
  VideoTrackResult& result = *result_out;
  result = VideoTrackResult{};
  ThrowIfInvalid(options);
  result.stages = {{"detect"}, {"track"}, {"overlay"}, {"write"}};
  const vision::FrameSourceInfo info = source.Info();
  const double fps = info.fps > 0 ? info.fps : models.fps;
  std::unique_ptr<vision::Detector> own_detector;
  if (detector == nullptr) {
    own_detector = std::make_unique<vision::SilhouetteDetector>(options.detector);
    detector = own_detector.get();
  }
  const std::unique_ptr<Tracker> tracker = MakeTracker(options.kind, models, options.tracker);

  // The sinks: the given ones, the overlay MP4 and PNG, and the result's record.
  std::vector<std::unique_ptr<FrameSink>> owned;
  if (!options.overlay_mp4.empty()) {
    auto video = std::make_unique<OverlayVideoSink>(options.overlay_mp4, fps, options.overlay_codec);
    result.overlay_codec = video->Codec();
    owned.push_back(std::move(video));
  }
  if (!options.snapshot_png.empty())
    owned.push_back(std::make_unique<SnapshotSink>(options.snapshot_png, options.snapshot_frame));
  owned.push_back(std::make_unique<ResultSink>(&result, options.keep_frames));
  std::vector<FrameSink*> all = sinks;
  for (const auto& s : owned) all.push_back(s.get());

  DetectStage detect(detector, &result.stages[0]);
  TrackStage track(tracker.get(), models, &result.stages[1]);
  OverlayStage overlay(models, !options.overlay_mp4.empty() || !options.snapshot_png.empty(), &result.stages[2]);
  WriteStage write(all, &result.stages[3], &progress, info.frame_count);

  vision::PipelineOptions po;
  po.queue_capacity = options.queue_capacity;
  po.mode = options.live ? vision::PipelineMode::kLive : vision::PipelineMode::kOffline;
  vision::Pipeline pipeline(po);
  pipeline.AddSink(write, pipeline.AddStage(overlay, pipeline.AddStage(track, pipeline.AddStage(detect, pipeline.AddSource(source)))));
  const auto t0 = Clock::now();
  result.stated_frame_count = info.frame_count;
  std::exception_ptr error;
  try {
    result.pipeline = pipeline.Run(stop);
  } catch (...) {
    error = std::current_exception();  // rethrown once the figures of the partial run are in
  }
  result.wall_s = MsSince(t0) / 1000.0;
  result.decode_failures = static_cast<int64_t>(source.NumDecodeFailures());
  if (error) std::rethrow_exception(error);
  if (!result.pipeline.stop_requested) result.frames_short_of_count = source.FramesShortOfCount();
}

void RunVideoTrackingInto(vision::FrameSource& source, const HierarchicalModelSet& models,
                          const VideoTrackOptions& options, VideoTrackResult* result, const std::atomic<bool>* stop,
                          const ProgressCallback& progress) {
  RunVideoTrackingInto(source, nullptr, models, options, {}, result, stop, progress);
}

VideoTrackResult RunVideoTracking(vision::FrameSource& source, const HierarchicalModelSet& models,
                                  const VideoTrackOptions& options, const std::atomic<bool>* stop,
                                  const ProgressCallback& progress) {
  VideoTrackResult result;
  RunVideoTrackingInto(source, models, options, &result, stop, progress);
  return result;
}

}  // namespace hgpt::pipeline
