#include "vision/points_detector.h"

#include <algorithm>
#include <utility>

#include "core/common/error.h"

namespace hgpt::vision {

PointsDetector::PointsDetector(ObservationSequence sequence, const std::string& source)
    : sequence_(std::move(sequence)) {
  auto by_index = [](const FrameObservation& a, const FrameObservation& b) { return a.frame_index < b.frame_index; };
  std::stable_sort(sequence_.frames.begin(), sequence_.frames.end(), by_index);
  for (size_t i = 1; i < sequence_.frames.size(); ++i)
    if (sequence_.frames[i].frame_index == sequence_.frames[i - 1].frame_index)
      throw InputError(source, "frame " + std::to_string(sequence_.frames[i].frame_index) + " is given twice");
}

Detection PointsDetector::Process(VideoFrame frame) {
  Detection d;
  d.observation.frame_index = frame.frame_index;
  d.observation.time_ns = frame.time_ns;
  d.report.status = DetectionStatus::kNoPerson;
  const auto it = std::lower_bound(
      sequence_.frames.begin(), sequence_.frames.end(), frame.frame_index,
      [](const FrameObservation& o, uint64_t index) { return o.frame_index < index; });
  if (it != sequence_.frames.end() && it->frame_index == frame.frame_index) {
    d.observation = *it;
    d.observation.time_ns = frame.time_ns;
    d.report.status = DetectionStatus::kGiven;
  }
  d.image = std::move(frame.image);
  return d;
}

PointsFrameSource::PointsFrameSource(ObservationSequence sequence, std::string description)
    : sequence_(std::move(sequence)), description_(std::move(description)) {}

FrameStatus PointsFrameSource::Read(VideoFrame* frame) {
  frame->image = cv::Mat();
  if (next_ >= sequence_.frames.size()) {
    frame->status = FrameStatus::kEndOfStream;
    return Count(frame->status);
  }
  frame->frame_index = sequence_.frames[next_].frame_index;
  frame->time_ns = sequence_.frames[next_].time_ns;
  frame->status = FrameStatus::kOk;
  ++next_;
  return Count(frame->status);
}

FrameSourceInfo PointsFrameSource::Info() const {
  FrameSourceInfo info;
  info.fps = sequence_.fps;
  info.frame_size = cv::Size(sequence_.image_width, sequence_.image_height);
  info.frame_count = static_cast<int64_t>(sequence_.frames.size());
  return info;
}

}  // namespace hgpt::vision
