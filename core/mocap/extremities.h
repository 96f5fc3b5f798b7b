#pragma once
// The five extremity points and the pelvis (docs/design.md section 2), located by
// joint name so that CMU ASF skeletons and common BVH conversions both work.

#include <array>
#include <string>

#include "core/common/eigen_types.h"
#include "core/mocap/skeleton.h"

namespace hgpt {

// Order used everywhere a set of tracked points is stored.
enum class Extremity { kHead = 0, kLeftHand = 1, kRightHand = 2, kLeftFoot = 3, kRightFoot = 4, kPelvis = 5 };
inline constexpr std::array<const char*, kNumTrackedPoints> kExtremityNames = {
    "head", "left_hand", "right_hand", "left_foot", "right_foot", "pelvis"};

// Which joint's tip (or position for the pelvis) gives each point.
struct ExtremityJoints {
  std::array<int, kNumTrackedPoints> joint{};
  std::array<bool, kNumTrackedPoints> use_tip{};  // true: bone end; false: joint position
};

// Finds the joints (names compared without case): head top = tip of `head`
// (BVH `Head`), hand tips = tip of `lfingers`/`rfingers`, else `lhand`/`rhand`
// (BVH `LeftHandIndex1`, `LeftFingerBase`, `LeftHand`), foot tips = tip of
// `ltoes`/`rtoes` (BVH `LeftToeBase`, `LeftToe`), else of the foot, pelvis =
// root position. Throws InputError naming the skeleton and the missing point.
ExtremityJoints FindExtremityJoints(const Skeleton& skeleton);

// World positions (columns, metres) of the six points for a posed skeleton.
Eigen::Matrix<double, 3, kNumTrackedPoints> ExtremityPositions(const SkeletonPose& pose,
                                                              const ExtremityJoints& joints);

// The two hip joints (their positions are the hip centres): CMU `lfemur`
// and `rfemur`, BVH `LeftUpLeg`/`RightUpLeg` and common variants, compared
// without case. Hand marks put the pelvis at the middle of these, not at the
// root (docs/formats.md: Marks JSON). Throws InputError naming the skeleton
// when either is missing.
struct HipJoints {
  int left = -1;
  int right = -1;
};
HipJoints FindHipJoints(const Skeleton& skeleton);

// The middle of the hip centres of a posed skeleton (world, metres).
Vec3 MidHipPosition(const SkeletonPose& pose, const HipJoints& hips);

// How far the middle of the hips lies below the root in the rest pose (every
// channel 0), as a fraction of the rest pose's height (head top above the
// lower foot tip). CMU subject 35: about 0.07.
double RestMidHipDropFraction(const Skeleton& skeleton);

}  // namespace hgpt
