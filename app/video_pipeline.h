#pragma once
// The tracking pipeline of method.md 6: frame source -> 2-D detector ->
// particle filter -> overlay renderer -> writers, each stage on its own
// thread with bounded hand-offs (vision/pipeline.h), frame index and
// timestamp carried end to end.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/track_output.h"
#include "core/common/progress.h"
#include "core/tracking/tracker.h"
#include "vision/silhouette_detector.h"
#include "vision/pipeline.h"
#include "vision/video_source.h"

namespace hgpt::app {

struct VideoTrackOptions {
  TrackerKind kind = TrackerKind::kHierarchical;  // which tracker
  TrackerOptions tracker;                          // its options
  vision::DetectorOptions detector;                // the 2-D detector's
  // Makes the 2-D detector instead (e.g. a vision::PointsDetector for points
  // given in a file); empty: a vision::SilhouetteDetector with `detector`.
  std::function<std::unique_ptr<vision::Detector>()> make_detector;
  std::string overlay_mp4;     // overlay video to write (detections + skeleton | 3-D view); empty: none
  std::string snapshot_png;    // PNG of one overlay frame; empty: none
  int64_t snapshot_frame = 0;  // which frame (frame_index) goes to snapshot_png
  bool live = false;           // drop stale frames at the source instead of falling behind
  int queue_capacity = 4;      // frames in flight between two stages
  bool Check(std::string* error) const;
};

// Per-stage figures for --stats.
struct StageTiming {
  std::string name;
  double total_ms = 0.0;
  int64_t frames = 0;
};

struct VideoTrackResult {
  std::vector<TrackOutputFrame> frames;            // in frame order
  std::vector<vision::Detection> detections;       // the detector's output per frame (without images)
  std::vector<StageTiming> stages;                 // detect, track, overlay, write
  vision::PipelineStats pipeline;
  double wall_s = 0.0;
  int64_t decode_failures = 0;
  // Frames the stream ended short of its stated count (truncated or damaged
  // file; 0 when it ended complete, was stopped, or has no count).
  int64_t frames_short_of_count = 0;
  int64_t stated_frame_count = -1;  // the source's frame count (-1: unknown)
};

// Runs the pipeline over a source until its end, an error (rethrown here
// after every stage stopped) or *stop (outputs are still closed and valid).
VideoTrackResult RunVideoTracking(vision::FrameSource& source, const HierarchicalModelSet& models,
                                  const VideoTrackOptions& options, const std::atomic<bool>* stop = nullptr,
                                  const ProgressCallback& progress = {});

// The same, filling *result (cleared first) as frames leave the pipeline:
// when it throws, *result still holds every frame that reached the writer,
// in order (the outputs of a run that failed half-way). The writer's thread
// fills it, so read it only after the call has returned or thrown.
void RunVideoTrackingInto(vision::FrameSource& source, const HierarchicalModelSet& models,
                          const VideoTrackOptions& options, VideoTrackResult* result,
                          const std::atomic<bool>* stop = nullptr, const ProgressCallback& progress = {});

}  // namespace hgpt::app
