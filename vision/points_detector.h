#pragma once
// TEMPORARY SHIM until the vision-detector branch lands.
#include <string>
#include "vision/detector.h"
#include "vision/video_source.h"
namespace hgpt::vision {
class PointsDetector : public Detector {
 public:
  explicit PointsDetector(ObservationSequence seq) : seq_(std::move(seq)) {}
  Detection Process(VideoFrame frame) override {
    Detection d;
    d.observation.frame_index = frame.frame_index;
    d.observation.time_ns = frame.time_ns;
    d.report.status = DetectionStatus::kNoPerson;
    for (const FrameObservation& o : seq_.frames)
      if (o.frame_index == frame.frame_index) { d.observation = o; d.report.status = DetectionStatus::kGiven; }
    d.image = frame.image;
    return d;
  }
  void Reset() override {}
  std::string Name() const override { return "points"; }
 private:
  ObservationSequence seq_;
};
class PointsFrameSource : public FrameSource {
 public:
  PointsFrameSource(const ObservationSequence& seq, std::string name) : seq_(seq), name_(std::move(name)) {}
  FrameStatus Read(VideoFrame* frame) override {
    if (next_ >= seq_.frames.size()) { frame->status = FrameStatus::kEndOfStream; frame->image = cv::Mat(); return Count(frame->status); }
    frame->frame_index = seq_.frames[next_].frame_index;
    frame->time_ns = seq_.frames[next_].time_ns;
    frame->status = FrameStatus::kOk;
    frame->image = cv::Mat();
    ++next_;
    return Count(frame->status);
  }
  FrameSourceInfo Info() const override { FrameSourceInfo i; i.fps = seq_.fps; i.frame_size = cv::Size(seq_.image_width, seq_.image_height); i.frame_count = static_cast<int64_t>(seq_.frames.size()); return i; }
  std::string Description() const override { return name_; }
 private:
  ObservationSequence seq_;
  std::string name_;
  size_t next_ = 0;
};
}  // namespace hgpt::vision
