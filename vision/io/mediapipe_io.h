#pragma once
// MediaPipe Pose landmarks (docs/formats.md: MediaPipe Pose landmarks): the 33
// normalised landmarks per frame, in the JSON and CSV layouts described
// there, read into our six points through vision/io/keypoint_mapping.h; and
// writers of those layouts (tests, the bench).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/tracking/observation.h"
#include "vision/io/keypoint_mapping.h"

namespace hgpt::vision {

inline constexpr int kMediaPipePoseCount = 33;
// The indices the mapping uses (MediaPipe's left and right are the person's).
inline constexpr int kMpNose = 0, kMpLeftShoulder = 11, kMpRightShoulder = 12, kMpLeftElbow = 13,
                     kMpRightElbow = 14, kMpLeftIndex = 19, kMpRightIndex = 20, kMpLeftHip = 23,
                     kMpRightHip = 24, kMpLeftFootIndex = 31, kMpRightFootIndex = 32;

// One landmark: x, y normalised to the image width and height (0 and 1 the
// image edges), z relative depth (unused), visibility and presence in [0, 1].
struct MediaPipeLandmark {
  double x = 0.0, y = 0.0, z = 0.0;
  double visibility = 1.0;
  double presence = 1.0;
  bool given = false;  // false: absent from the file
};

// One frame: its number and its landmarks (empty: nobody found).
struct MediaPipeFrame {
  uint64_t frame = 0;
  std::optional<std::array<MediaPipeLandmark, kMediaPipePoseCount>> landmarks;
};

// The JSON layout: [{"frame": N, "landmarks": [{"x", "y", "z", "visibility",
// "presence"}, ... 33] or [] / null}, ...]. Throws InputError naming `path`
// and the entry (frames[3].landmarks[12].x).
std::vector<MediaPipeFrame> ParseMediaPipeJson(const std::string& text, const std::string& path);
// The CSV layouts: long (frame,landmark,x,y,z,visibility[,presence]) or wide
// (frame,x0,y0,z0,v0,...,x32,y32,z32,v32, or the same from x1 to x33).
// Throws InputError naming `path` and the 1-based line.
std::vector<MediaPipeFrame> ParseMediaPipeCsv(const std::string& text, const std::string& path);

std::string FormatMediaPipeJson(const std::vector<MediaPipeFrame>& frames);
// wide = true: the wide layout with 0-based names; false: the long layout
// with the presence column.
std::string FormatMediaPipeCsv(const std::vector<MediaPipeFrame>& frames, bool wide);

// True when `text` is one of the MediaPipe layouts above rather than an
// hgptrack-points file: a JSON whose top level is an array, or a CSV whose
// header starts frame,landmark or frame,x0 / frame,x1.
bool LooksLikeMediaPipe(const std::string& text);

// The body keypoints the mapping uses, in pixels of a width x height image
// (u = x * width - 0.5: pixel centres at integers); a landmark whose
// min(visibility, presence) is below min_visibility is not present.
BodyKeypoints MediaPipeKeypoints(const std::array<MediaPipeLandmark, kMediaPipePoseCount>& landmarks, int width,
                                 int height, double min_visibility);

// Our six points of every frame, mapped with MeasuredMediaPipeCorrection()
// (or the plain mapping when !options.correct). Throws InputError naming
// `path` when options lack the image size (> 0) or frame numbers do not increase.
ObservationSequence MapMediaPipeFrames(const std::vector<MediaPipeFrame>& frames, const ForeignPointsOptions& options,
                                       const std::string& path);

// Reads a .json or .csv MediaPipe file (layout by extension, then content).
ObservationSequence ReadMediaPipe(const std::string& path, const ForeignPointsOptions& options);

}  // namespace hgpt::vision
