#include "pipeline/video_pipeline.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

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
    result_->tracker_restarts += f.tracker_restarted ? 1 : 0;
    result_->ghosts.Add(f.detection.report, f.estimate.frame_index);
    if (f.detection.report.status == vision::DetectionStatus::kDecodeFailure && result_->first_missing_frame < 0)
      result_->first_missing_frame = static_cast<int64_t>(f.estimate.frame_index);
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
  const int id = d.report.target_id;
  if (restart_on_new_target_ && id >= 0 && last_target_id_ >= 0 && id != last_target_id_) {
    tracker_->Reset();
    f.tracker_restarted = true;
  }
  if (id >= 0) last_target_id_ = id;
  f.estimate = tracker_->Step(d.observation);
  f.track_ms = MsSince(t0);
  f.pose = ReconstructPose(models_, f.estimate.y_all);
  f.detection = std::move(d);
  timing_->total_ms += f.track_ms;
  ++timing_->frames;
  return f;
}

cv::Size OverlayPanelSize(const cv::Size& frame, int max_height_px) {
  if (max_height_px < 0)
    throw std::invalid_argument("OverlayPanelSize: max_height_px must be >= 0 (got " + std::to_string(max_height_px) +
                                ")");
  if (max_height_px == 0 || frame.height <= max_height_px) return frame;
  const double s = static_cast<double>(max_height_px) / frame.height;
  return {std::max(1, static_cast<int>(std::lround(frame.width * s))), max_height_px};
}

namespace {

// The resize from `from` to `to` pixels, per axis. Pixel centres are
// integers (docs/design.md 6), so the centre u of the resized image's pixel
// is at (u + 0.5) / s - 0.5 in the source.
struct DrawingScale {
  double sx, sy;
  DrawingScale(const cv::Size& from, const cv::Size& to, const char* who) {
    if (from.width <= 0 || from.height <= 0 || to.width <= 0 || to.height <= 0)
      throw std::invalid_argument(std::string(who) + ": the sizes must be positive");
    sx = static_cast<double>(to.width) / from.width;
    sy = static_cast<double>(to.height) / from.height;
  }
  cv::Point2d operator()(double x, double y) const { return cv::Point2d((x + 0.5) * sx - 0.5, (y + 0.5) * sy - 0.5); }
  Vec2 operator()(const Vec2& p) const { return Vec2((p.x() + 0.5) * sx - 0.5, (p.y() + 0.5) * sy - 0.5); }
};

}  // namespace

vision::Detection ScaleDetectionForDrawing(const vision::Detection& d, const cv::Size& from, const cv::Size& to) {
  const DrawingScale map(from, to, "ScaleDetectionForDrawing");
  const double sx = map.sx, sy = map.sy;
  vision::Detection out;
  out.observation = d.observation;
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    const cv::Point2d p = map(d.observation.points_px[j].x(), d.observation.points_px[j].y());
    // An unseen point stays at zero (docs/architecture.md: A detector).
    if (d.observation.visible[j]) out.observation.points_px[j] = Vec2(p.x, p.y);
  }
  const vision::DetectorReport& r = d.report;
  vision::DetectorReport& o = out.report;
  o.status = r.status;
  o.num_blobs = r.num_blobs;
  o.blob_area_px = r.blob_area_px * sx * sy;
  o.target_reason = r.target_reason;
  o.target_id = r.target_id;
  o.ghost_found = r.ghost_found;
  o.background_repaired = r.background_repaired;
  o.centroid_px = map(r.centroid_px.x, r.centroid_px.y);
  // Box edges lie half a pixel from the centres: edge x maps to x * s.
  const int x0 = static_cast<int>(std::lround(r.blob_box.x * sx));
  const int y0 = static_cast<int>(std::lround(r.blob_box.y * sy));
  o.blob_box = cv::Rect(x0, y0, static_cast<int>(std::lround(r.blob_box.br().x * sx)) - x0,
                        static_cast<int>(std::lround(r.blob_box.br().y * sy)) - y0);
  o.contour.reserve(r.contour.size());
  for (const cv::Point& c : r.contour) {
    const cv::Point2d p = map(c.x, c.y);
    o.contour.emplace_back(cvRound(p.x), cvRound(p.y));
  }
  o.peaks = r.peaks;
  for (vision::StarPeak& p : o.peaks) {
    p.point_px = map(p.point_px.x, p.point_px.y);
    p.distance_px *= sy;
    p.prominence_px *= sy;
  }
  return out;
}

PoseEstimate ScaleEstimateForDrawing(const PoseEstimate& estimate, const cv::Size& from, const cv::Size& to) {
  const DrawingScale map(from, to, "ScaleEstimateForDrawing");
  PoseEstimate out = estimate;
  // The reprojection scales with the height (the panel keeps the aspect).
  out.scale_px_per_m *= map.sy;
  if (estimate.pelvis_px) out.pelvis_px = map(*estimate.pelvis_px);
  // The camera along the ray is the resized image's pinhole camera.
  out.ray_camera_focal_px *= map.sy;
  if (estimate.ray_camera_principal_point_px)
    out.ray_camera_principal_point_px = map(*estimate.ray_camera_principal_point_px);
  return out;
}

OverlayStage::OverlayStage(const HierarchicalModelSet& models, bool enabled, StageTiming* timing, int max_height_px)
    : models_(models), enabled_(enabled), timing_(timing), max_height_px_(max_height_px),
      topology_(TopologyFromSkeleton(models.skeleton)) {
  if (max_height_px_ < 0)
    throw std::invalid_argument("OverlayStage: max_height_px must be >= 0 (got " + std::to_string(max_height_px_) +
                                ")");
}

OverlayStage::~OverlayStage() = default;

TrackedFrame OverlayStage::Process(TrackedFrame f) {
  if (!enabled_) return f;
  // A frame without an image (lost in decoding, or a slot that a variable
  // frame rate left empty: vision::VideoFileSource's timestamp gaps) is
  // still a frame of the track: it shows the last image, dimmed, with the
  // prediction, so that the overlay keeps one frame per output frame and the
  // clip's timing (docs/formats.md: Frames missing from the stream). Before
  // any frame had an image there is nothing to show, and the frame is left out.
  const bool missing = f.detection.image.empty();
  if (missing && last_image_.empty()) return f;
  // Held, not copied: the frame's image is never drawn on (the panel below
  // is a copy), and a new frame brings a new buffer.
  if (!missing) last_image_ = f.detection.image;
  const cv::Mat& image = last_image_;  // this frame's, or for a missing frame the last one
  const auto t0 = Clock::now();
  const cv::Size full = image.size();
  const cv::Size size = OverlayPanelSize(full, max_height_px_);
  const bool scaled = size != full;
  // The marks of a downscaled frame are drawn in its own coordinates: the
  // detections mapped, and the estimate's scale S (paper eq. 23) by the same
  // factor, so the reprojection lands where the full-size one would.
  cv::Mat left;
  vision::Detection scaled_detection;
  PoseEstimate scaled_estimate;
  if (scaled) {
    cv::resize(image, left, size, 0, 0, cv::INTER_AREA);
    scaled_detection = ScaleDetectionForDrawing(f.detection, full, size);
    scaled_estimate = ScaleEstimateForDrawing(f.estimate, full, size);
  } else {
    left = image.clone();
  }
  if (missing) left = MissingFrameImage(left, f.estimate.frame_index);
  const vision::Detection& drawn = scaled ? scaled_detection : f.detection;
  const PoseEstimate& drawn_estimate = scaled ? scaled_estimate : f.estimate;
  if (!missing) vision::DrawDetection(left, drawn);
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
  DrawEstimate(drawn, drawn_estimate, f.pose, &left);
  SkeletonPose standing = f.pose;
  // The heading-frame pose has the pelvis at the origin: stand it on the
  // renderer's ground plane (y = 0) at the training pelvis height.
  const Vec3 lift(0.0, models_.PelvisHeightM(), 0.0);
  for (auto& q : standing.position_m) q += lift;
  for (auto& q : standing.tip_m) q += lift;
  cv::Mat right = renderer_->Render(BuildBodyDrawList(standing, topology_), cam);
  if (models_.NumMotions() > 1) {
    // The motion posterior (docs/design.md: Several motions), most probable first.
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

std::string DescribeGhosts(const vision::GhostTally& ghosts) {
  if (ghosts.checks == 0 || ghosts.repairs > 0) return "";
  return "the background holds a ghost, first found at frame " + std::to_string(ghosts.first_frame) + " (" +
         std::to_string(ghosts.checks) +
         " checks): something the frames sampled for it saw has gone, most likely a person who stayed in one place; "
         "the background shows it instead of the scene there, so a person who comes to it can be missed. "
         "--detector-repair-ghosts makes it "
         "background, or give a clean plate with --background IMAGE (docs/detector.md: Ghosts)";
}

std::string DescribeMissingFrames(const VideoTrackResult& result, const vision::FrameSource& source) {
  if (result.decode_failures <= 0) return "";
  std::string first;
  if (result.first_missing_frame >= 0) {
    first = "the first is frame " + std::to_string(result.first_missing_frame);
    // A frame that is a file of its own (an image folder) and has no image
    // is a file that is not a readable image: name it.
    const std::string file = source.FrameFile(static_cast<uint64_t>(result.first_missing_frame));
    if (!file.empty()) first += ", " + file + ", not a readable image";
    first += "; ";
  }
  return source.Description() + ": " + std::to_string(result.decode_failures) +
         " frames have no image (" + first +
         "they could not be decoded, or the stream's timestamps skip them, as a variable frame rate does); they "
         "are tracked as frames with no point seen, keep their frame numbers, and show the last image dimmed in "
         "the overlay (docs/formats.md: Frames missing from the stream)";
}

namespace {

// Closes every sink; rethrows the first error after all were closed.
void CloseAll(const std::vector<FrameSink*>& sinks) {
  std::exception_ptr first;
  for (FrameSink* s : sinks) {
    try {
      s->Close();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace

TrackedFrame WriteStage::Process(TrackedFrame f) {
  const auto t0 = Clock::now();
  for (FrameSink* s : sinks_) s->Write(f);
  Count(timing_, t0);
  if (*progress_) (*progress_)({"tracking", timing_->frames, expected_, f.estimate.ess, "ess"});
  return f;
}

void WriteStage::Finish() { CloseAll(sinks_); }

void EncodeStage::Process(TrackedFrame f) {
  const auto t0 = Clock::now();
  for (FrameSink* s : sinks_) s->Write(f);
  Count(timing_, t0);
}

void EncodeStage::Finish() { CloseAll(sinks_); }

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
  if (overlay_height_px < 0) {
    if (error) *error = "overlay_height_px must be >= 0 (got " + std::to_string(overlay_height_px) + ")";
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
  result.stages = {{"detect"}, {"track"}, {"overlay"}, {"write"}, {"encode"}};
  const vision::FrameSourceInfo info = source.Info();
  const double fps = info.fps > 0 ? info.fps : models.fps;
  std::unique_ptr<vision::Detector> own_detector;
  if (detector == nullptr) {
    own_detector = std::make_unique<vision::SilhouetteDetector>(options.detector);
    detector = own_detector.get();
  }
  // docs/design.md: The assumed field of view.
  const std::unique_ptr<Tracker> tracker =
      MakeTracker(options.kind, models, ForImageSize(options.tracker, info.frame_size.width, info.frame_size.height));

  // The sinks: the given ones and the result's record on the write stage;
  // the overlay MP4 and PNG on the encode stage after it.
  std::vector<std::unique_ptr<FrameSink>> owned;
  std::vector<FrameSink*> images;
  if (!options.overlay_mp4.empty()) {
    auto video = std::make_unique<OverlayVideoSink>(options.overlay_mp4, fps, options.overlay_codec);
    result.overlay_codec = video->Codec();
    images.push_back(video.get());
    owned.push_back(std::move(video));
  }
  if (!options.snapshot_png.empty()) {
    owned.push_back(std::make_unique<SnapshotSink>(options.snapshot_png, options.snapshot_frame));
    images.push_back(owned.back().get());
  }
  owned.push_back(std::make_unique<ResultSink>(&result, options.keep_frames));
  std::vector<FrameSink*> files = sinks;
  files.push_back(owned.back().get());

  DetectStage detect(detector, &result.stages[0]);
  TrackStage track(tracker.get(), models, &result.stages[1], options.restart_on_new_target);
  OverlayStage overlay(models, !images.empty(), &result.stages[2], options.overlay_height_px);
  WriteStage write(files, &result.stages[3], &progress, info.frame_count);
  EncodeStage encode(images, &result.stages[4]);

  vision::PipelineOptions po;
  po.queue_capacity = options.queue_capacity;
  po.mode = options.live ? vision::PipelineMode::kLive : vision::PipelineMode::kOffline;
  vision::Pipeline pipeline(po);
  auto tracked = pipeline.AddStage(overlay, pipeline.AddStage(track, pipeline.AddStage(detect, pipeline.AddSource(source))));
  if (images.empty())
    pipeline.AddSink(write, tracked);
  else
    pipeline.AddSink(encode, pipeline.AddStage(write, tracked));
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
