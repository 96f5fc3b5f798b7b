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

}  // namespace

ExtremityJoints FindExtremityJoints(const Skeleton& skeleton) {
  const std::string skeleton_name = "skeleton '" + (skeleton.name().empty() ? std::string("<unnamed>") : skeleton.name()) + "'";
  if (skeleton.NumJoints() == 0) throw InputError(skeleton_name, "no joints");
  ExtremityJoints out;
  for (int p = 0; p < kNumTrackedPoints - 1; ++p) {
    int found = -1;
    for (const char* name : kCandidates[p]) {
      found = FindJointNoCase(skeleton, name);
      if (found >= 0) break;
    }
    if (found < 0) {
      std::string tried;
      for (const char* name : kCandidates[p]) tried += std::string(tried.empty() ? "" : ", ") + name;
      throw InputError(skeleton_name, std::string("no joint for the ") + kExtremityNames[p] +
                                          " point (looked for " + tried + ")");
    }
    out.joint[p] = found;
    out.use_tip[p] = true;
  }
  out.joint[static_cast<int>(Extremity::kPelvis)] = 0;
  out.use_tip[static_cast<int>(Extremity::kPelvis)] = false;
  return out;
}

HipJoints FindHipJoints(const Skeleton& skeleton) {
  const std::string skeleton_name = "skeleton '" + (skeleton.name().empty() ? std::string("<unnamed>") : skeleton.name()) + "'";
  std::array<int, 2> found{-1, -1};
  for (int side = 0; side < 2; ++side) {
    for (const char* name : kHipCandidates[side]) {
      found[side] = FindJointNoCase(skeleton, name);
      if (found[side] >= 0) break;
    }
    if (found[side] < 0) {
      std::string tried;
      for (const char* name : kHipCandidates[side]) tried += std::string(tried.empty() ? "" : ", ") + name;
      throw InputError(skeleton_name, std::string("no joint for the ") + (side == 0 ? "left" : "right") +
                                          " hip (looked for " + tried + ")");
    }
  }
  return {found[0], found[1]};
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
    throw InputError("skeleton '" + skeleton.name() + "'", "its rest pose has the head top no higher than the feet");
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
