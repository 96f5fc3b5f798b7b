#pragma once
// Given 2-D points as a detector and as a frame source (docs/architecture.md,
// "A detector"): `track --points FILE` runs the same pipeline as a video, with
// the file's frames as the source and its points as the detections; with a
// VIDEO the video is the source and the points replace the detector.

#include <string>

#include "core/tracking/observation.h"
#include "vision/detector.h"
#include "vision/video_source.h"

namespace hgpt::vision {

class PointsDetector : public Detector {
 public:
  // Throws InputError naming `source` when two frames share an index.
  PointsDetector(ObservationSequence sequence, const std::string& source = "points");
  // The observation of frame.frame_index, with status kGiven; a frame the
  // file does not list has nothing visible and status kNoPerson.
  Detection Process(VideoFrame frame) override;
  void Reset() override {}
  std::string Name() const override { return "points"; }

 private:
  ObservationSequence sequence_;  // frames sorted by index
};

// One frame per points frame, in the file's order, with its frame_index and
// time_ns and an empty image.
class PointsFrameSource : public FrameSource {
 public:
  PointsFrameSource(ObservationSequence sequence, std::string description);
  FrameStatus Read(VideoFrame* frame) override;
  FrameSourceInfo Info() const override;
  std::string Description() const override { return description_; }

 private:
  ObservationSequence sequence_;
  std::string description_;
  size_t next_ = 0;
};

}  // namespace hgpt::vision
