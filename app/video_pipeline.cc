#include "app/video_pipeline.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cmath>
#include <exception>
#include <memory>

#include "core/common/error.h"
#include "render/body_draw_list.h"
#include "render/body_renderer.h"
#include "render/camera.h"
#include "render/overlay.h"
#include "vision/overlay.h"

namespace hgpt::app {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct TrackedFrame {
  vision::Detection detection;
  PoseEstimate estimate;
  double track_ms = 0.0;
  cv::Mat composed;
};

struct DetectStage {
  std::unique_ptr<vision::Detector> detector;
  StageTiming* timing;
  vision::Detection Process(vision::VideoFrame frame) {
    const auto t0 = Clock::now();
    vision::Detection d = detector->Process(std::move(frame));
    timing->total_ms += MsSince(t0);
    ++timing->frames;
    return d;
  }
};

struct TrackStage {
  std::unique_ptr<Tracker> tracker;
  StageTiming* timing;
  TrackedFrame Process(vision::Detection d) {
    const auto t0 = Clock::now();
    TrackedFrame f;
    f.estimate = tracker->Step(d.observation);
    f.track_ms = MsSince(t0);
    f.detection = std::move(d);
    timing->total_ms += f.track_ms;
    ++timing->frames;
    return f;
  }
};

// Draws the detections and the reprojected estimate on the frame (weak
// perspective at the estimated view and scale about the pelvis), and a 3-D
// view of the estimate from a fixed oblique camera beside it.
struct OverlayStage {
  const HierarchicalModelSet& models;
  bool enabled;
  StageTiming* timing;
  BodyTopology topology;
  std::unique_ptr<BodyRenderer> renderer;

  TrackedFrame Process(TrackedFrame f) {
    if (!enabled || f.detection.image.empty()) return f;
    const auto t0 = Clock::now();
    cv::Mat left = f.detection.image.clone();
    vision::DrawDetection(left, f.detection);
    if (!renderer) {
      BodyRendererOptions ro;
      ro.msaa_samples = 0;  // a preview panel: speed over smooth edges
      renderer = std::make_unique<BodyRenderer>(ro);
    }
    const Camera cam = MakeLookAtCamera(Vec3(2.4, 1.6, 3.0), Vec3(0, 0.9, 0), left.cols, left.rows, 45.0);
    SideBySideOptions so;
    so.left_title = "video: detections + reprojected estimate";
    so.right_title = "3-D estimate";
    if (!f.estimate.started) {
      // Nothing to show until the filter starts (the background is still
      // being learned, or the person is not in view yet).
      cv::Mat right = renderer->Render(BodyDrawList{}, cam);
      cv::putText(right, "waiting for the person", cv::Point(16, right.rows / 2), cv::FONT_HERSHEY_SIMPLEX, 0.8,
                  cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
      f.composed = ComposeSideBySide(left, right, so);
      timing->total_ms += MsSince(t0);
      ++timing->frames;
      return f;
    }
    const SkeletonPose pose = ReconstructPose(models, f.estimate.y_all);
    const Mat23 p = ProjectionRows(f.estimate.view);
    const FrameObservation& obs = f.detection.observation;
    Vec2 pelvis_px = obs.visible[kPelvisIndex] ? obs.points_px[kPelvisIndex]
                                               : Vec2(0.5 * left.cols, 0.5 * left.rows);
    auto px = [&](const Vec3& q) {
      const Vec2 u = pelvis_px + f.estimate.scale_px_per_m * (p * (q - pose.position_m[0]));
      return cv::Point(static_cast<int>(std::lround(u.x())), static_cast<int>(std::lround(u.y())));
    };
    for (int j = 0; j < static_cast<int>(pose.position_m.size()); ++j) {
      cv::line(left, px(pose.position_m[j]), px(pose.tip_m[j]), cv::Scalar(40, 220, 40), 2, cv::LINE_AA);
    }
    SkeletonPose centred = pose;
    // The heading-frame pose has the pelvis at the origin: stand it on the
    // renderer's ground plane (y = 0) at the training pelvis height.
    const Vec3 lift(0.0, models.root.empty() ? 0.95 : models.root.front().height_m, 0.0);
    for (auto& q : centred.position_m) q += lift;
    for (auto& q : centred.tip_m) q += lift;
    const cv::Mat right = renderer->Render(BuildBodyDrawList(centred, topology), cam);
    f.composed = ComposeSideBySide(left, right, so);
    timing->total_ms += MsSince(t0);
    ++timing->frames;
    return f;
  }
};

struct WriteSink {
  std::string path;
  double fps;
  StageTiming* timing;
  VideoTrackResult* result;
  const ProgressCallback* progress;
  int64_t expected;
  std::string snapshot;
  int64_t snapshot_frame;
  cv::VideoWriter writer;

  void Process(TrackedFrame f) {
    const auto t0 = Clock::now();
    if (!path.empty() && !f.composed.empty()) {
      if (!writer.isOpened()) {
        writer.open(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, f.composed.size());
        if (!writer.isOpened()) throw InputError(path, "cannot open the overlay video for writing");
      }
      writer.write(f.composed);
    }
    if (!snapshot.empty() && static_cast<int64_t>(f.estimate.frame_index) == snapshot_frame && !f.composed.empty()) {
      if (!cv::imwrite(snapshot, f.composed)) throw InputError(snapshot, "cannot write the PNG snapshot");
    }
    TrackOutputFrame out;
    out.estimate = f.estimate;
    out.observation = f.detection.observation;
    out.step_ms = f.track_ms;
    out.detection = vision::DetectionStatusName(f.detection.report.status);
    result->frames.push_back(out);
    vision::Detection light = f.detection;
    light.image.release();
    light.report.foreground.release();
    light.report.silhouette.release();
    result->detections.push_back(std::move(light));
    timing->total_ms += MsSince(t0);
    ++timing->frames;
    if (*progress) (*progress)({"tracking video", timing->frames, expected, f.estimate.ess, "ess"});
  }
  void Finish() {
    if (writer.isOpened()) writer.release();
  }
};

}  // namespace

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

VideoTrackResult RunVideoTracking(vision::FrameSource& source, const HierarchicalModelSet& models,
                                  const VideoTrackOptions& options, const std::atomic<bool>* stop,
                                  const ProgressCallback& progress) {
  VideoTrackResult result;
  RunVideoTrackingInto(source, models, options, &result, stop, progress);
  return result;
}

void RunVideoTrackingInto(vision::FrameSource& source, const HierarchicalModelSet& models,
                          const VideoTrackOptions& options, VideoTrackResult* result_out,
                          const std::atomic<bool>* stop, const ProgressCallback& progress) {
  VideoTrackResult& result = *result_out;
  result = VideoTrackResult{};
  ThrowIfInvalid(options);
  result.stages = {{"detect"}, {"track"}, {"overlay"}, {"write"}};
  const vision::FrameSourceInfo info = source.Info();
  const double fps = info.fps > 0 ? info.fps : models.fps;
  DetectStage detect{options.make_detector ? options.make_detector() : vision::MakeSilhouetteDetector(options.detector),
                     &result.stages[0]};
  TrackStage track{MakeTracker(options.kind, models, options.tracker), &result.stages[1]};
  OverlayStage overlay{models, !options.overlay_mp4.empty() || !options.snapshot_png.empty(), &result.stages[2], TopologyFromSkeleton(models.skeleton),
                       nullptr};
  WriteSink write{options.overlay_mp4, fps, &result.stages[3], &result, &progress, info.frame_count,
                  options.snapshot_png, options.snapshot_frame, {}};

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

}  // namespace hgpt::app
