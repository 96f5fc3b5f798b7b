#pragma once
// Hand marks of a video (docs/formats.md: Marks JSON, "hgptrack-marks"
// version 1): the reader that `hgptrack eval video --marks` uses and the
// writer that `render-mocap --marks-out` uses.
//
//   {"format": "hgptrack-marks", "version": 1, "image_size": [W, H],
//    "view": {"theta_deg": [lo, hi], "phi_deg": [lo, hi]},          (optional)
//    "frames": {"60": {"head_top": [x, y], "pelvis": [x, y],
//                      "hands": [[x, y], null], "foot_tips": [[x, y], [x, y]]}}}

#include <string>

#include "core/eval/video_marks.h"

namespace hgpt::vision {

// Reads a marks file. Every error is an InputError naming the file, the
// line of the frame (or field) it is in when it can be placed, and the JSON
// path ("frames[\"60\"].hands[1]"): a malformed document, a wrong format or
// version, a frame key that is not a decimal frame number, a coordinate
// that is not a finite number or lies outside the image, more frames than
// kMaxPointsFrames, a file larger than kMaxTextInputBytes.
VideoMarks ReadMarks(const std::string& path);
VideoMarks ParseMarksJson(const std::string& text, const std::string& path);

// The marks as a JSON document that ParseMarksJson reads back exactly
// (coordinates with up to 17 significant digits, frames in increasing order).
std::string FormatMarksJson(const VideoMarks& marks);

}  // namespace hgpt::vision
