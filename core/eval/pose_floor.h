#pragma once
// How near a model set's training poses come to a test clip's: the error a
// tracker could reach by picking the best training pose in every frame.

#include <vector>

#include "core/mocap/skeleton.h"
#include "core/tracking/model_set.h"

namespace hgpt {

// The pose floor of a test clip (docs/design.md: Subjects): for each of the
// frames [first_frame, first_frame + num_frames) of `test_motion`, the MPJPE,
// scored as RunTracker scores it, of the training frame nearest to it, over
// every motion of `models`, the training angles on `output_skeleton` (the
// model's skeleton, or one with the test body's bone lengths). A tracker
// that returned the best training pose in every frame would score about
// their mean; only interpolation between training poses does better.
// Throws std::invalid_argument for frames outside the motion or a skeleton
// whose joint count differs from the test motion's.
std::vector<double> PoseFloorErrorsM(const HierarchicalModelSet& models, const Skeleton& output_skeleton,
                                     const Motion& test_motion, int first_frame, int num_frames);

}  // namespace hgpt
