#pragma once
// BVH reader and writer. Offsets and root positions are converted to metres
// using `length_unit_m` (BVH files have no unit field); the writer writes
// centimetres by default since Blender's importer and most tools expect it.
//
// Reading: any channel order ("Zrotation Yrotation Xrotation" composes as
// Rz*Ry*Rx), any joint may have position channels. Position channels give
// the joint's translation from its parent and replace its OFFSET, as Blender
// reads them; Motion::frames stores them as (value - OFFSET) because the
// Joint model adds translation channels to offset_m. A joint's tip is its End
// Site, else its first child's start, else the joint itself. A rate within
// 0.1 % of an integer (".0083333") is snapped to it (120 fps).
//
// Writing: every joint gets "Zrotation Yrotation Xrotation"; the root and
// joints with translation channels get Xposition Yposition Zposition first.
// End Sites are written for leaves. A non-leaf joint whose tip is not where
// its first child starts gets an End Site after its children (accepted by
// Blender; never needed for ASF skeletons, whose children start at the
// parent's end; all extremity points are leaves), so no tip is lost.

#include <cstdint>
#include <string>
#include <vector>

#include "core/mocap/skeleton.h"

namespace hgpt {

struct BvhReadOptions {
  double length_unit_m = 0.01;  // metres per BVH length unit (cm by default)
  // True when length_unit_m > 0; else *error names the field and value.
  bool Check(std::string* error) const;
};

// Reads a BVH file. Throws InputError naming the file and line.
Motion ReadBvh(const std::string& path, const BvhReadOptions& options = {});
// Parses BVH text; `path` is only used in messages.
Motion ParseBvh(const std::string& text, const std::string& path, const BvhReadOptions& options = {});

struct BvhWriteOptions {
  double length_unit_m = 0.01;  // metres per written length unit (cm)
  int precision = 6;            // significant digits of written numbers
  // True when length_unit_m > 0 and precision is in [1, 17].
  bool Check(std::string* error) const;
};

// The BVH text of a skeleton, a header and then a line per frame, for files
// written as frames arrive (docs/formats.md: Track output BVH). FormatBvh is the
// header with the count and every frame's line.
class BvhFormatter {
 public:
  // Throws std::invalid_argument for an empty skeleton or fps <= 0, and
  // OptionsError for bad options.
  BvhFormatter(const Skeleton& skeleton, double fps, const BvhWriteOptions& options = {});
  // HIERARCHY ... MOTION, "Frames: <frame_count_text>", "Frame Time: 1/fps".
  // A writer that does not know the count yet passes a placeholder padded
  // with spaces and overwrites it in place at the end (readers skip the
  // spaces).
  std::string Header(const std::string& frame_count_text) const;
  // The line (ending in '\n') of one frame of skeleton.NumChannels() values.
  // Successive calls keep each joint's Euler angles continuous, so frames
  // must come in order.
  std::string FrameLine(const VecX& frame);
  int64_t FramesFormatted() const { return frames_; }

 private:
  Mat3 ParentRest(int j) const;

  Skeleton skeleton_;
  double fps_;
  BvhWriteOptions options_;
  std::vector<Mat3> rest_;
  std::vector<bool> writes_position_;
  std::vector<std::string> names_;
  std::vector<std::vector<int>> children_;
  std::vector<int> written_order_;
  std::vector<Vec3> previous_;
  int64_t frames_ = 0;
};

// Writes a motion as BVH. Skeletons with pre-rotations (from ASF) are baked
// into world-aligned rest frames with ZYX rotation channels, so the joint
// positions of every frame are preserved (tested by round trip).
// Throws std::runtime_error when the file cannot be written.
void WriteBvh(const Motion& motion, const std::string& path, const BvhWriteOptions& options = {});
// The BVH text WriteBvh writes (Frame Time = 1 / fps).
std::string FormatBvh(const Motion& motion, const BvhWriteOptions& options = {});

}  // namespace hgpt
