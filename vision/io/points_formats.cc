#include "vision/io/points_formats.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.h"
#include "vision/io/mediapipe_io.h"
#include "vision/io/openpose_io.h"
#include "vision/io/points_io.h"

namespace hgpt::vision {

std::string PointsFormatName(PointsFormat format) {
  switch (format) {
    case PointsFormat::kAuto: return "auto";
    case PointsFormat::kHgpt: return "hgpt";
    case PointsFormat::kOpenPose: return "openpose";
    case PointsFormat::kMediaPipe: return "mediapipe";
  }
  return "auto";
}

PointsFormat ParsePointsFormat(const std::string& name) {
  for (PointsFormat f : {PointsFormat::kAuto, PointsFormat::kHgpt, PointsFormat::kOpenPose, PointsFormat::kMediaPipe}) {
    if (PointsFormatName(f) == name) return f;
  }
  throw OptionsError("points format must be auto, hgpt, openpose or mediapipe (got '" + name + "')");
}

PointsFormat ResolvePointsFormat(const std::string& path, PointsFormat format) {
  if (format != PointsFormat::kAuto) return format;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return PointsFormat::kOpenPose;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open points file");
  // The header decides; 64 KiB holds any header of ours or MediaPipe's.
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (in.bad()) throw InputError(path, "read error");
  return LooksLikeMediaPipe(head) ? PointsFormat::kMediaPipe : PointsFormat::kHgpt;
}

ObservationSequence ReadPointsAs(const std::string& path, PointsFormat format, const ForeignPointsOptions& options) {
  format = ResolvePointsFormat(path, format);
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(path, ec);
  if (format == PointsFormat::kOpenPose) return ReadOpenPoseFolder(path, options);
  if (folder)
    throw InputError(path, "a folder is read as OpenPose output (--points-format openpose or auto), not as " +
                               PointsFormatName(format));
  if (format == PointsFormat::kMediaPipe) return ReadMediaPipe(path, options);
  return ReadPoints(path);
}

}  // namespace hgpt::vision
