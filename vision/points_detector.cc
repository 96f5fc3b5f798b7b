#include "vision/points_detector.h"

#include <algorithm>
#include <utility>

#include "core/common/error.h"

namespace hgpt::vision {
namespace {

// Frames are looked up by binary search and yielded in order: the indices
// must increase (ReadPoints already requires it of files).
void ThrowUnlessIncreasing(const ObservationSequence& sequence, const std::string& source_name) {
  for (size_t i = 1; i < sequence.frames.size(); ++i) {
    const uint64_t previous = sequence.frames[i - 1].frame_index, current = sequence.frames[i].frame_index;
    if (current <= previous)
      throw InputError(source_name, "frames[" + std::to_string(i) + "]: frame numbers must increase (got " +
                                        std::to_string(current) + " after " + std::to_string(previous) + ")");
  }
}

}  // namespace

PointsDetector::PointsDetector(ObservationSequence sequence, std::string source_name)
    : sequence_(std::move(sequence)) {
  ThrowUnlessIncreasing(sequence_, source_name);
}

std::string PointsDetector::Name() const { return "points"; }

Detection PointsDetector::Process(VideoFrame frame) {
  Detection d;
  d.observation.frame_index = frame.frame_index;
  d.observation.time_ns = frame.time_ns;
  if (frame.status != FrameStatus::kOk) {
    d.report.status = DetectionStatus::kDecodeFailure;
    return d;
  }
  d.image = std::move(frame.image);
  const auto it = std::lower_bound(
      sequence_.frames.begin(), sequence_.frames.end(), frame.frame_index,
      [](const FrameObservation& o, uint64_t index) { return o.frame_index < index; });
  if (it == sequence_.frames.end() || it->frame_index != frame.frame_index) {
    d.report.status = DetectionStatus::kNoPerson;
    return d;
  }
  d.observation = *it;
  d.report.status = DetectionStatus::kGiven;
  return d;
}

PointsFrameSource::PointsFrameSource(const ObservationSequence& sequence, std::string source_name)
    : source_name_(std::move(source_name)) {
  ThrowUnlessIncreasing(sequence, source_name_);
  stamps_.reserve(sequence.frames.size());
  for (const FrameObservation& o : sequence.frames) stamps_.push_back({o.frame_index, o.time_ns});
  info_.fps = sequence.fps;
  info_.frame_size = cv::Size(sequence.image_width, sequence.image_height);
  // The span of its frame numbers, from its first: gaps stay gaps, so fewer
  // frames may come (FrameRangeSource places a range within this span).
  if (!stamps_.empty()) {
    info_.first_frame = stamps_.front().frame_index;
    info_.frame_count = static_cast<int64_t>(stamps_.back().frame_index - stamps_.front().frame_index + 1);
  } else {
    info_.frame_count = 0;
  }
}

FrameStatus PointsFrameSource::Read(VideoFrame* frame) {
  frame->image.release();
  if (next_ >= stamps_.size()) {
    frame->status = FrameStatus::kEndOfStream;
    return FrameStatus::kEndOfStream;
  }
  frame->frame_index = stamps_[next_].frame_index;
  frame->time_ns = stamps_[next_].time_ns;
  frame->status = FrameStatus::kOk;
  ++next_;
  return Count(FrameStatus::kOk);
}

}  // namespace hgpt::vision
