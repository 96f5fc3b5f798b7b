#include "pipeline/sinks.h"

#include <opencv2/imgcodecs.hpp>

#include <exception>
#include <utility>

#include "core/common/error.h"

namespace hgpt::pipeline {

TrackOutputFrame ToTrackRecord(const TrackedFrame& f) {
  TrackOutputFrame out;
  out.estimate = f.estimate;
  out.observation = f.detection.observation;
  out.step_ms = f.track_ms;
  out.detection = vision::DetectionStatusName(f.detection.report.status);
  out.joints_m = PelvisRelativeJoints(f.pose);
  return out;
}

TrackFileSink::TrackFileSink(TrackFilePaths paths, const HierarchicalModelSet& models, double fps,
                             std::string tracker_name, uint64_t first_frame)
    : paths_(std::move(paths)), models_(models), fps_(fps), tracker_name_(std::move(tracker_name)),
      first_frame_(first_frame) {}

void TrackFileSink::Write(const TrackedFrame& frame) {
  if (frame.estimate.frame_index < first_frame_) return;
  frames_.push_back(ToTrackRecord(frame));
}

void TrackFileSink::Close() {
  if (frames_.empty()) return;
  std::exception_ptr first;
  auto attempt = [&first](const std::string& path, const auto& write) {
    if (path.empty()) return;
    try {
      write();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  };
  attempt(paths_.bvh, [&] { WriteTrackBvh(paths_.bvh, models_, frames_, fps_); });
  attempt(paths_.json, [&] { WriteTrackJson(paths_.json, models_, frames_, fps_, tracker_name_); });
  attempt(paths_.csv, [&] { WriteTrackCsv(paths_.csv, models_, frames_); });
  if (first) std::rethrow_exception(first);
}

void OverlayVideoSink::Write(const TrackedFrame& frame) {
  if (!frame.composed.empty()) writer_.Write(frame.composed);
}

void SnapshotSink::Write(const TrackedFrame& frame) {
  if (frame.estimate.frame_index != frame_index_ || frame.composed.empty()) return;
  if (!cv::imwrite(path_, frame.composed)) throw InputError(path_, "cannot write the PNG snapshot");
}

}  // namespace hgpt::pipeline
