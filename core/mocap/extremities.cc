#include "core/mocap/extremities.h"

#include <algorithm>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/mocap/text_lines.h"

namespace hgpt {
namespace {

// Candidate joint names per point, most distal first, compared without case:
// CMU ASF names, then cgspeed/MotionBuilder BVH names, then common variants.
const std::array<std::vector<const char*>, kNumTrackedPoints - 1> kCandidates = {{
    {"head", "Head"},
    {"lfingers", "lhand", "LeftHandIndex1", "LeftFingerBase", "LeftHand", "LHand", "l_hand"},
    {"rfingers", "rhand", "RightHandIndex1", "RightFingerBase", "RightHand", "RHand", "r_hand"},
    {"ltoes", "LeftToeBase", "LeftToe", "LToe", "l_toe", "lfoot", "LeftFoot"},
    {"rtoes", "RightToeBase", "RightToe", "RToe", "r_toe", "rfoot", "RightFoot"},
}};

const std::array<std::vector<const char*>, 2> kHipCandidates = {{
    {"lfemur", "LeftUpLeg", "LeftHip", "LeftThigh", "LThigh", "LHip", "l_hip", "l_thigh"},
    {"rfemur", "RightUpLeg", "RightHip", "RightThigh", "RThigh", "RHip", "r_hip", "r_thigh"},
}};

int FindJointNoCase(const Skeleton& skeleton, const char* name) {
  const std::string wanted = mocap_internal::Lower(name);
  for (int j = 0; j < skeleton.NumJoints(); ++j) {
    if (mocap_internal::Lower(skeleton.joint(j).name) == wanted) return j;
  }
  return -1;
}

// How errors name a skeleton.
std::string SkeletonName(const Skeleton& skeleton) {
  return "skeleton '" + (skeleton.name().empty() ? std::string("<unnamed>") : skeleton.name()) + "'";
}

// The first of `candidates` the skeleton has; InputError naming the
// skeleton, `what` and every name tried when it has none.
int FindFirstJoint(const Skeleton& skeleton, const std::vector<const char*>& candidates, const std::string& what) {
  for (const char* name : candidates) {
    const int found = FindJointNoCase(skeleton, name);
    if (found >= 0) return found;
  }
  std::string tried;
  for (const char* name : candidates) tried += std::string(tried.empty() ? "" : ", ") + name;
  throw InputError(SkeletonName(skeleton), "no joint for the " + what + " (looked for " + tried + ")");
}

}  // namespace

ExtremityJoints FindExtremityJoints(const Skeleton& skeleton) {
  if (skeleton.NumJoints() == 0) throw InputError(SkeletonName(skeleton), "no joints");
  ExtremityJoints out;
  for (int p = 0; p < kNumTrackedPoints - 1; ++p) {
    out.joint[p] = FindFirstJoint(skeleton, kCandidates[p], std::string(kExtremityNames[p]) + " point");
    out.use_tip[p] = true;
  }
  out.joint[static_cast<int>(Extremity::kPelvis)] = 0;
  out.use_tip[static_cast<int>(Extremity::kPelvis)] = false;
  return out;
}

HipJoints FindHipJoints(const Skeleton& skeleton) {
  return {FindFirstJoint(skeleton, kHipCandidates[0], "left hip"),
          FindFirstJoint(skeleton, kHipCandidates[1], "right hip")};
}

Vec3 MidHipPosition(const SkeletonPose& pose, const HipJoints& hips) {
  return 0.5 * (pose.position_m.at(hips.left) + pose.position_m.at(hips.right));
}

double RestMidHipDropFraction(const Skeleton& skeleton) {
  const HipJoints hips = FindHipJoints(skeleton);
  const ExtremityJoints points = FindExtremityJoints(skeleton);
  const SkeletonPose rest = skeleton.ForwardKinematics(VecX::Zero(skeleton.NumChannels()));
  const Eigen::Matrix<double, 3, kNumTrackedPoints> p = ExtremityPositions(rest, points);
  const double feet_y = std::min(p(1, static_cast<int>(Extremity::kLeftFoot)), p(1, static_cast<int>(Extremity::kRightFoot)));
  const double height = p(1, static_cast<int>(Extremity::kHead)) - feet_y;
  if (!(height > 0.0))
    throw InputError(SkeletonName(skeleton), "its rest pose has the head top no higher than the feet");
  return (rest.position_m.at(0).y() - MidHipPosition(rest, hips).y()) / height;
}

Eigen::Matrix<double, 3, kNumTrackedPoints> ExtremityPositions(const SkeletonPose& pose,
                                                              const ExtremityJoints& joints) {
  Eigen::Matrix<double, 3, kNumTrackedPoints> points;
  for (int p = 0; p < kNumTrackedPoints; ++p) {
    const int j = joints.joint[p];
    points.col(p) = joints.use_tip[p] ? pose.tip_m.at(j) : pose.position_m.at(j);
  }
  return points;
}

}  // namespace hgpt
