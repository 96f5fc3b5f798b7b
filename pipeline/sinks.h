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

#include "core/mocap/bvh.h"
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
  // The track stage started the tracker afresh at this frame: the detector
  // follows a new person (docs/detector.md: A new person).
  bool tracker_restarted = false;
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

// The track files of the estimate (docs/formats.md: Track output JSON Lines, "Streaming and crashes"), written as
// the frames arrive, so that a run that dies keeps what it tracked:
// - PREFIX.jsonl: a header line, then one JSON object per frame;
// - PREFIX.csv: a row per frame;
// - PREFIX.bvh: the header with a padded frame count, then a line per frame;
//   the count is set at Close();
// - PREFIX.json: the single document, made at Close() from the JSON Lines.
// The files are flushed together at most kFlushIntervalS apart (BVH, CSV,
// then the JSON Lines, so the JSON Lines never hold a frame the others
// lack). `hgptrack recover PREFIX` (pipeline/recover.h) finishes the files
// of a run that was killed. An empty path is not written; a JSON document
// needs its JSON Lines. Frames with frame_index < first_frame are left out
// (the demo's empty opening). Nothing is written when no frame came.
struct TrackFilePaths {
  std::string bvh;
  std::string json;
  std::string csv;
  std::string jsonl;
  // PREFIX.bvh, PREFIX.json, PREFIX.csv, PREFIX.jsonl.
  static TrackFilePaths WithPrefix(const std::string& prefix) {
    return {prefix + ".bvh", prefix + ".json", prefix + ".csv", prefix + ".jsonl"};
  }
};

// The BVH frame-count field the streaming writer leaves and fills at the
// end: wide enough for any int64.
inline constexpr int kBvhFrameCountWidth = 20;

class TrackFileSink : public FrameSink {
 public:
  static constexpr double kFlushIntervalS = 0.5;

  // Throws std::invalid_argument for a JSON path without a JSON Lines path,
  // OptionsError for bad options.
  TrackFileSink(TrackFilePaths paths, const HierarchicalModelSet& models, double fps, std::string tracker_name,
                TrackFileOptions options = {}, uint64_t first_frame = 0);
  ~TrackFileSink() override;
  // Appends the frame to every file (opened at the first frame); flushes
  // when kFlushIntervalS has passed. Throws InputError naming the file that
  // cannot be written; the others go on to Close().
  void Write(const TrackedFrame& frame) override;
  // Flushes, sets the BVH frame count, writes the JSON document. When a file
  // fails the others are still finished, then the first error is rethrown.
  void Close() override;
  int64_t FramesWritten() const { return frames_; }

 private:
  class Stream;
  void Open();
  void Flush();

  TrackFilePaths paths_;
  const HierarchicalModelSet& models_;
  double fps_;
  std::string tracker_name_;
  TrackFileOptions options_;
  uint64_t first_frame_;
  std::unique_ptr<Stream> bvh_, csv_, jsonl_;
  std::unique_ptr<BvhFormatter> bvh_formatter_;
  std::unique_ptr<TrackBvhMotion> bvh_motion_;
  int64_t bvh_count_offset_ = -1;  // byte offset of the BVH frame count
  int64_t frames_ = 0;
  double last_flush_s_ = 0.0;
  bool opened_ = false;
  bool closed_ = false;
};

// Writes the JSON document of a track from its JSON Lines (the first
// `max_frames` frames; -1: all), streaming, through a temporary file renamed
// at the end. Returns the frames written. Throws InputError naming the file
// and line of a JSON Lines file that does not parse.
int64_t WriteTrackJsonFromLines(const std::string& jsonl_path, const std::string& json_path,
                                int64_t max_frames = -1);

// The overlay images as an MP4 (frames without an overlay image are skipped).
class OverlayVideoSink : public FrameSink {
 public:
  OverlayVideoSink(std::string path, double fps, VideoCodec codec = VideoCodec::kAuto)
      : writer_(std::move(path), fps, codec) {}
  void Write(const TrackedFrame& frame) override;
  void Close() override { writer_.Close(); }
  int64_t FramesWritten() const { return writer_.FramesWritten(); }
  std::string Codec() const { return writer_.Codec(); }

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
