#include "pipeline/points_sink.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <sstream>

#include "core/common/error.h"
#include "core/common/version.h"
#include "core/mocap/extremities.h"
#include "pipeline/output_files.h"

namespace hgpt::pipeline {
namespace {

// The shortest text that reads back as the same double.
std::string Shortest(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ec == std::errc() ? end : buf);
}

bool HasExtension(const std::string& path, const std::string& ext) {
  if (path.size() < ext.size()) return false;
  std::string tail = path.substr(path.size() - ext.size());
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
  return tail == ext;
}

}  // namespace

PointsFileSink::PointsFileSink(std::string path, double fps, int image_width, int image_height)
    : path_(std::move(path)) {
  if (HasExtension(path_, ".json")) {
    json_ = true;
  } else if (HasExtension(path_, ".csv")) {
    json_ = false;
  } else {
    throw InputError(path_, "unknown points file type (expected .json or .csv)");
  }
  MakeParentDirectories(path_);
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) throw InputError(path_, "cannot create file");
  // The same header as vision/io/points_io.cc's writers.
  if (json_) {
    nlohmann::json names = nlohmann::json::array();
    for (const char* n : kExtremityNames) names.push_back(n);
    Put("{\n \"format\": \"hgptrack-points\",\n \"version\": 1,\n \"hgptrack_version\": " +
        nlohmann::json(BuildVersion()).dump() + ",\n \"fps\": " + nlohmann::json(fps).dump() +
        ",\n \"image_width\": " + std::to_string(image_width) + ",\n \"image_height\": " +
        std::to_string(image_height) + ",\n \"point_names\": " + names.dump() + ",\n \"frames\": [");
  } else {
    std::ostringstream out;
    out << "# fps=" << Shortest(fps) << " image_width=" << image_width << " image_height=" << image_height << "\nframe,time_ns";
    for (const char* n : kExtremityNames) out << "," << n << "_u," << n << "_v," << n << "_visible," << n << "_confidence";
    out << "\n";
    Put(out.str());
  }
}

PointsFileSink::~PointsFileSink() {
  if (file_ != nullptr) std::fclose(file_);
}

void PointsFileSink::Put(const std::string& text) {
  if (file_ == nullptr) throw InputError(path_, "write after close");
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0)
    throw InputError(path_, "write error");
}

void PointsFileSink::Write(const TrackedFrame& frame) {
  const FrameObservation& o = frame.detection.observation;
  if (json_) {
    nlohmann::json points = nlohmann::json::array();
    for (int j = 0; j < kNumTrackedPoints; ++j)
      points.push_back({o.points_px[j].x(), o.points_px[j].y(), o.visible[j] ? 1 : 0, o.confidence[j]});
    const nlohmann::json jf = {{"frame", o.frame_index}, {"time_ns", o.time_ns}, {"points", points}};
    Put(std::string(first_frame_ ? "\n  " : ",\n  ") + jf.dump());
  } else {
    std::ostringstream out;
    out << o.frame_index << "," << o.time_ns;
    for (int j = 0; j < kNumTrackedPoints; ++j)
      out << "," << Shortest(o.points_px[j].x()) << "," << Shortest(o.points_px[j].y()) << ","
          << (o.visible[j] ? 1 : 0) << "," << Shortest(o.confidence[j]);
    out << "\n";
    Put(out.str());
  }
  first_frame_ = false;
}

void PointsFileSink::Close() {
  if (file_ == nullptr) return;
  if (json_) Put("\n ]\n}\n");
  const bool failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed) throw InputError(path_, "write error");
}

}  // namespace hgpt::pipeline
