#pragma once
// The frame path of the product (docs/design.md 6, docs/architecture.md):
// frame source -> detector (any vision::Detector) -> tracker, which
// reconstructs each frame's pose once -> overlay -> sinks, each stage on its
// own thread with bounded hand-offs (vision/pipeline.h), frame index and
// timestamp carried end to end. track VIDEO, track --points (a points file
// as the source and the detector), the demo and the tests all run it; the
// GUI steps the same stage objects itself (pipeline/gui_worker.h).

#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/progress.h"
#include "core/mocap/skeleton.h"
#include "core/tracking/tracker.h"
#include "pipeline/sinks.h"
#include "pipeline/track_output.h"
#include "pipeline/video_writer.h"
#include "render/body_draw_list.h"
#include "render/body_renderer.h"
#include "vision/silhouette_detector.h"
#include "vision/pipeline.h"
#include "vision/video_source.h"

namespace hgpt::pipeline {

// Per-stage figures for --stats.
struct StageTiming {
  std::string name;
  double total_ms = 0.0;
  int64_t frames = 0;
};

// The detect stage: any detector, timed.
class DetectStage {
 public:
  DetectStage(vision::Detector* detector, StageTiming* timing) : detector_(detector), timing_(timing) {}
  vision::Detection Process(vision::VideoFrame frame);

 private:
  vision::Detector* detector_;
  StageTiming* timing_;
};

// The track stage: one filter step, then the frame's one pose reconstruction.
// `restart_on_new_target`: when the detector follows a new person (a new
// DetectorReport::target_id after another), the tracker is Reset() before
// the frame, so the new person gets the automatic start of their own view
// and pose instead of the last person's (docs/detector.md: A new person).
class TrackStage {
 public:
  TrackStage(Tracker* tracker, const HierarchicalModelSet& models, StageTiming* timing,
             bool restart_on_new_target = true)
      : tracker_(tracker), models_(models), timing_(timing), restart_on_new_target_(restart_on_new_target) {}
  TrackedFrame Process(vision::Detection detection);

 private:
  Tracker* tracker_;
  const HierarchicalModelSet& models_;
  StageTiming* timing_;
  bool restart_on_new_target_;
  int last_target_id_ = -1;
};

// The size the overlay draws a frame of `frame` pixels at: the frame's own
// when it is at most `max_height_px` tall (or max_height_px is 0), else
// max_height_px tall with the aspect kept (width rounded, at least 1).
// Throws std::invalid_argument for a negative max_height_px.
cv::Size OverlayPanelSize(const cv::Size& frame, int max_height_px);

// A copy of `detection` for drawing on its image resized from `from` to `to`
// pixels (cv::resize's geometry: a pixel centre u maps to (u + 0.5) * s - 0.5
// per axis): the points, centroid, contour, star peaks and blob box mapped,
// the images and masks left empty. Throws std::invalid_argument for an empty size.
vision::Detection ScaleDetectionForDrawing(const vision::Detection& detection, const cv::Size& from,
                                           const cv::Size& to);
// The same for an estimate: S, its fitted pelvis and its camera along the
// ray (focal length and principal point) in the resized image's pixels.
PoseEstimate ScaleEstimateForDrawing(const PoseEstimate& estimate, const cv::Size& from, const cv::Size& to);

// The overlay stage: the frame with its detections and the reprojected
// estimate, beside a 3-D view of the estimate from a fixed oblique camera.
// A frame taller than max_height_px (> 0) is first downscaled (INTER_AREA) to
// OverlayPanelSize, the marks drawn in the scaled coordinates and the 3-D
// panel rendered at that size, so the cost of drawing, rendering and
// encoding is bounded whatever the input's size (docs/design.md 6, the
// throughput at HD sizes); a frame at or below the bound is drawn as it is.
// A frame without an image shows the last image, dimmed, with its own
// prediction (the overlay keeps one frame per output frame). Disabled:
// frames pass through untouched.
class OverlayStage {
 public:
  // max_height_px >= 0 (0: every frame at its own size); throws
  // std::invalid_argument for a negative one.
  OverlayStage(const HierarchicalModelSet& models, bool enabled, StageTiming* timing, int max_height_px = 0);
  ~OverlayStage();
  TrackedFrame Process(TrackedFrame frame);

 private:
  const HierarchicalModelSet& models_;
  bool enabled_;
  StageTiming* timing_;
  int max_height_px_;
  BodyTopology topology_;
  std::unique_ptr<BodyRenderer> renderer_;  // made on the stage's own thread (GL context)
  cv::Mat last_image_;                      // the last frame's image (a frame without one shows it)
};

// The track files' stage: hands every frame to each FrameSink in order,
// passes it on, and closes them all at the end, however the run ends.
class WriteStage {
 public:
  WriteStage(std::vector<FrameSink*> sinks, StageTiming* timing, const ProgressCallback* progress, int64_t expected)
      : sinks_(std::move(sinks)), timing_(timing), progress_(progress), expected_(expected) {}
  TrackedFrame Process(TrackedFrame frame);
  // Closes every sink; rethrows the first error after all were closed.
  void Finish();

 private:
  std::vector<FrameSink*> sinks_;
  StageTiming* timing_;
  const ProgressCallback* progress_;
  int64_t expected_;
};

// The pipeline's last stage when the run writes images (the overlay MP4, the
// PNG): its sinks get every frame in order on a thread of their own, so the
// video encoding overlaps the drawing of the next frames and the track files
// (docs/design.md 6). It comes after the write stage, so the track files
// hold every frame the video holds, also when the video fails.
class EncodeStage {
 public:
  EncodeStage(std::vector<FrameSink*> sinks, StageTiming* timing) : sinks_(std::move(sinks)), timing_(timing) {}
  void Process(TrackedFrame frame);
  // Closes every sink; rethrows the first error after all were closed.
  void Finish();

 private:
  std::vector<FrameSink*> sinks_;
  StageTiming* timing_;
};

struct VideoTrackOptions {
  TrackerKind kind = TrackerKind::kHierarchical;  // which tracker
  TrackerOptions tracker;                          // its options
  vision::DetectorOptions detector;                // the silhouette detector's (when no detector is given)
  std::string overlay_mp4;     // overlay video to write (detections + skeleton | 3-D view); empty: none
  // Height in pixels the overlay (MP4 and PNG) draws a taller frame at, its
  // panels downscaled (OverlayStage); 0: the frame's own size; >= 0.
  int overlay_height_px = kDefaultOverlayHeightPx;
  static constexpr int kDefaultOverlayHeightPx = 540;
  VideoCodec overlay_codec = VideoCodec::kAuto;  // its codec (pipeline/video_writer.h)
  std::string snapshot_png;    // PNG of one overlay frame; empty: none
  int64_t snapshot_frame = 0;  // which frame (frame_index) goes to snapshot_png
  bool live = false;           // drop stale frames at the source instead of falling behind
  // Start the tracker afresh when the detector follows a new person (TrackStage).
  bool restart_on_new_target = true;
  int queue_capacity = 4;      // frames in flight between two stages
  // Keep every frame's record and detection (without images) in the result
  // (tests, the demo's scoring); the file sinks do not need it.
  bool keep_frames = true;
  bool Check(std::string* error) const;
};

struct VideoTrackResult {
  std::vector<TrackOutputFrame> frames;            // in frame order (keep_frames)
  std::vector<vision::Detection> detections;       // the detector's output per frame, without images (keep_frames)
  std::vector<StageTiming> stages;                 // detect, track, overlay, write, encode
  vision::PipelineStats pipeline;
  double wall_s = 0.0;
  int64_t frames_written = 0;                      // frames that reached the sinks
  bool any_started = false;                        // some frame's estimate started (a person was seen)
  std::map<std::string, int64_t> detection_counts; // frames per detector status
  double mean_ess = 0.0;                           // effective sample size, mean over the started frames
  int64_t resampled_frames = 0;                    // frames after which the filter resampled
  int64_t tracker_restarts = 0;                    // frames where the tracker started afresh for a new person
  vision::GhostTally ghosts;                       // found and repaired (docs/detector.md: Ghosts)
  int64_t decode_failures = 0;
  int64_t first_missing_frame = -1;  // frame number of the first frame without an image (-1: none)
  // Frames the stream ended short of its stated count (truncated or damaged
  // file; 0 when it ended complete, was stopped, or has no count).
  int64_t frames_short_of_count = 0;
  int64_t stated_frame_count = -1;  // the source's frame count (-1: unknown)
  std::string overlay_codec;        // the overlay video's codec ("h264", "mpeg4"); empty: no overlay video
};

// The warning for a run whose source gave frames without an image: how
// many, the first (for an image folder, its file), what they are and how
// they were tracked; empty when there were none.
std::string DescribeMissingFrames(const VideoTrackResult& result, const vision::FrameSource& source);

// The warning for a run whose background held a ghost that was left in it
// (docs/detector.md: Ghosts; the repair off): where it was first found, how
// often, what it does and what to do; empty when none was found or the
// ghosts were repaired.
std::string DescribeGhosts(const vision::GhostTally& ghosts);

// Runs the pipeline over a source until its end, an error (rethrown here
// after every stage stopped and every sink closed) or *stop (outputs are
// still closed and valid). `detector` may be null: a silhouette detector on
// options.detector is used. `sinks` get every frame in order, besides the
// overlay MP4 and PNG of the options. *result (cleared first) is filled as
// frames leave the pipeline: when this throws, it still holds every frame
// that reached the sinks, in order. The sink thread fills it, so read it only
// after the call has returned or thrown.
void RunVideoTrackingInto(vision::FrameSource& source, vision::Detector* detector,
                          const HierarchicalModelSet& models, const VideoTrackOptions& options,
                          const std::vector<FrameSink*>& sinks, VideoTrackResult* result,
                          const std::atomic<bool>* stop = nullptr, const ProgressCallback& progress = {});

// The same with the silhouette detector and no extra sink, returning the result.
VideoTrackResult RunVideoTracking(vision::FrameSource& source, const HierarchicalModelSet& models,
                                  const VideoTrackOptions& options, const std::atomic<bool>* stop = nullptr,
                                  const ProgressCallback& progress = {});
void RunVideoTrackingInto(vision::FrameSource& source, const HierarchicalModelSet& models,
                          const VideoTrackOptions& options, VideoTrackResult* result,
                          const std::atomic<bool>* stop = nullptr, const ProgressCallback& progress = {});

}  // namespace hgpt::pipeline
