#pragma once
// Where tracked frames go (docs/architecture.md, "Adding a sink"): one
// interface, and the BVH, JSON, CSV, MP4 and PNG sinks of `hgptrack track`.
// The pipeline's write stage hands each frame, in order, to every sink, and
// closes them all at the end of the run, however it ends (end of stream,
// stop request, error), so the files hold every frame that was tracked.

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/mocap/skeleton.h"
#include "core/tracking/model_set.h"
#include "core/tracking/tracker.h"
#include "pipeline/track_output.h"
#include "pipeline/video_writer.h"
#include "vision/detector.h"

namespace hgpt::pipeline {

// One frame after the track stage (and the overlay stage, when it runs).
struct TrackedFrame {
  vision::Detection detection;  // the detector's output, with the frame's image
  PoseEstimate estimate;
  // ReconstructPose of the estimate (heading frame, pelvis at the origin):
  // made once, by the track stage, for every sink and the overlay.
  SkeletonPose pose;
  double track_ms = 0.0;  // filter time of the frame
  cv::Mat composed;       // the overlay image (empty when the overlay is off)
};

// The record the track files hold for a frame.
TrackOutputFrame ToTrackRecord(const TrackedFrame& frame);

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // One frame; frames arrive in order, on one thread.
  virtual void Write(const TrackedFrame& frame) = 0;
  // The end of the run (also after an error): finish the file. Called once.
  virtual void Close() = 0;
};

// The track files of the estimate (pipeline/track_output.h): BVH, JSON and
// CSV, written at Close() from one record list of the frames received (an
// empty path is not written). Frames with frame_index < first_frame are left
// out (the demo's empty opening). Nothing is written when no frame came.
struct TrackFilePaths {
  std::string bvh;
  std::string json;
  std::string csv;
  // PREFIX.bvh, PREFIX.json, PREFIX.csv.
  static TrackFilePaths WithPrefix(const std::string& prefix) {
    return {prefix + ".bvh", prefix + ".json", prefix + ".csv"};
  }
};

class TrackFileSink : public FrameSink {
 public:
  TrackFileSink(TrackFilePaths paths, const HierarchicalModelSet& models, double fps, std::string tracker_name,
                uint64_t first_frame = 0);
  void Write(const TrackedFrame& frame) override;
  // Writes every file; when one fails the others are still written, then the
  // first error is rethrown.
  void Close() override;
  const std::vector<TrackOutputFrame>& frames() const { return frames_; }

 private:
  TrackFilePaths paths_;
  const HierarchicalModelSet& models_;
  double fps_;
  std::string tracker_name_;
  uint64_t first_frame_;
  std::vector<TrackOutputFrame> frames_;
};

// The overlay images as an MP4 (frames without an overlay image are skipped).
class OverlayVideoSink : public FrameSink {
 public:
  OverlayVideoSink(std::string path, double fps) : writer_(std::move(path), fps) {}
  void Write(const TrackedFrame& frame) override;
  void Close() override { writer_.Close(); }
  int64_t FramesWritten() const { return writer_.FramesWritten(); }

 private:
  Mp4Writer writer_;
};

// The overlay image of one frame as a PNG.
class SnapshotSink : public FrameSink {
 public:
  SnapshotSink(std::string path, uint64_t frame_index) : path_(std::move(path)), frame_index_(frame_index) {}
  void Write(const TrackedFrame& frame) override;
  void Close() override {}

 private:
  std::string path_;
  uint64_t frame_index_;
};

}  // namespace hgpt::pipeline
