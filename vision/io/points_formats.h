#pragma once
// Which reader a `track --points` input goes to (docs/formats.md: Choosing
// the points format): our points files (vision/io/points_io.h), an OpenPose
// folder (openpose_io.h) or MediaPipe landmarks (mediapipe_io.h).

#include <string>

#include "core/tracking/observation.h"
#include "vision/io/keypoint_mapping.h"

namespace hgpt::vision {

enum class PointsFormat { kAuto, kHgpt, kOpenPose, kMediaPipe };

// "auto", "hgpt", "openpose", "mediapipe".
std::string PointsFormatName(PointsFormat format);
// The inverse; throws OptionsError for another name.
PointsFormat ParsePointsFormat(const std::string& name);

// kAuto resolved: a folder is OpenPose; a file is MediaPipe when its content
// says so (LooksLikeMediaPipe), else ours. Any other format is returned as
// given. Throws InputError when the file cannot be read.
PointsFormat ResolvePointsFormat(const std::string& path, PointsFormat format);

// Reads `path` in `format` (kAuto resolved first). `options` serve the other
// tools' formats only; ours carries its own fps and image size. Throws
// InputError naming the file (and the frame or line) for bad input,
// including a folder given as one of the file formats.
ObservationSequence ReadPointsAs(const std::string& path, PointsFormat format, const ForeignPointsOptions& options);

}  // namespace hgpt::vision
