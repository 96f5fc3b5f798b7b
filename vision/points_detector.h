#pragma once
// Points given in a file (vision/io/points_io.h) instead of detected: a
// Detector that looks each frame's points up by frame_index, and a
// FrameSource that yields one image-less frame per points frame. Together
// they run `track --points` through the same pipeline as a video
// (PointsFrameSource -> PointsDetector -> tracker); a video source with a
// PointsDetector pairs a video with hand-made points, for overlays.

#include <cstdint>
#include <string>
#include <vector>

#include "core/tracking/observation.h"
#include "vision/detector.h"
#include "vision/video_source.h"

namespace hgpt::vision {

class PointsDetector : public Detector {
 public:
  // Throws InputError naming `source_name` (the file) when the frame indices
  // of the sequence do not increase.
  explicit PointsDetector(ObservationSequence sequence, std::string source_name = "points");

  // The observation whose frame_index is frame.frame_index, as given (its
  // time_ns too), with status kGiven; no entry: nothing visible, kNoPerson,
  // the frame's index and time. A frame that failed to decode gives
  // kDecodeFailure with no visible point. The frame's image (empty for a
  // PointsFrameSource) is passed on for overlays.
  Detection Process(VideoFrame frame) override;

  // Nothing to forget: each frame is looked up on its own.
  void Reset() override {}

  // "points".
  std::string Name() const override;

  // The points it gives.
  const ObservationSequence& sequence() const { return sequence_; }

 private:
  ObservationSequence sequence_;
};

// One frame per frame of a points sequence: its frame_index and time_ns,
// status kOk and an empty image; gaps in the frame indices stay gaps.
class PointsFrameSource : public FrameSource {
 public:
  // Throws InputError naming `source_name` when the frame indices do not
  // increase.
  explicit PointsFrameSource(const ObservationSequence& sequence, std::string source_name = "points");

  FrameStatus Read(VideoFrame* frame) override;
  // The sequence's fps and image size (0 x 0 when unknown); first_frame its
  // first frame number and frame_count the span to its last (a sequence with
  // gaps gives fewer frames than that).
  FrameSourceInfo Info() const override { return info_; }
  std::string Description() const override { return source_name_; }

 private:
  struct Stamp {
    uint64_t frame_index;
    int64_t time_ns;
  };
  std::string source_name_;
  std::vector<Stamp> stamps_;
  FrameSourceInfo info_;
  size_t next_ = 0;
};

}  // namespace hgpt::vision
