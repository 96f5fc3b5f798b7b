#pragma once
// One motion from several trials of one skeleton, e.g. a walk, then a jog,
// then a walk (docs/design.md: Several motions, "walk -> jog -> walk"): each
// trial after the first is turned and moved on the ground so that it starts
// where the motion so far leaves off, and the junction is cross-faded.

#include <vector>

#include "core/mocap/skeleton.h"

namespace hgpt {

struct ConcatenatedMotion {
  Motion motion;
  // Index of the part each frame comes from (in a blend: the part with the
  // larger weight, the later one on a tie).
  std::vector<int> part_of_frame;
  // First frame of each part in `motion` (where its blend starts, for p > 0).
  std::vector<int> part_start;
};

// Concatenates `parts` (same skeleton channel count and frame rate; each at
// least blend_frames + 1 frames long). Part p > 0 is placed by its features
// (features.h): its heading is turned and its ground track moved so that its
// frame 0 lies on the motion so far - on frame n - blend_frames when blending,
// else one step (the last step repeated) after the last frame. Over the
// blend_frames overlapping frames the angles (wrapped), heading and root
// position go linearly from the earlier part to the later one. Throws
// InputError for parts that cannot be joined, std::invalid_argument for an
// empty list or a negative blend.
ConcatenatedMotion ConcatenateMotions(const std::vector<Motion>& parts, int blend_frames);

}  // namespace hgpt
