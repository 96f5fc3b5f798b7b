// The hip joints and the rest-pose mid-hip drop (core/mocap/extremities.h)
// on a hand-built skeleton whose figures are closed forms, and on CMU 35.
#include "core/mocap/extremities.h"

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

Joint Bone(const std::string& name, int parent, const Vec3& offset, const Vec3& tip) {
  Joint j;
  j.name = name;
  j.parent = parent;
  j.offset_m = offset;
  j.tip_offset_m = tip;
  j.channels = {ChannelKind::kRx};
  j.rotation_order = {ChannelKind::kRx};
  return j;
}

// Root at the origin; hips at y = -0.08 and -0.12 (middle -0.10); toe tips
// at -0.08 - 0.90 - 0.02 = -1.00 and -0.12 - 0.86 - 0.02 = -1.00; head top at
// 0.60 + 0.20 = 0.80. Height 1.80, drop 0.10.
Skeleton Figure(const std::string& left_hip_name) {
  Joint root;
  root.name = "Hips";
  root.channels = {ChannelKind::kTx, ChannelKind::kTy, ChannelKind::kTz, ChannelKind::kRy};
  root.rotation_order = {ChannelKind::kRy};
  return Skeleton({root,
                   Bone(left_hip_name, 0, Vec3(0.10, -0.08, 0.0), Vec3(0.0, -0.90, 0.05)),
                   Bone("LeftToeBase", 1, Vec3(0.0, -0.90, 0.05), Vec3(0.0, -0.02, 0.10)),
                   Bone("RightUpLeg", 0, Vec3(-0.10, -0.12, 0.0), Vec3(0.0, -0.86, 0.05)),
                   Bone("RightToeBase", 3, Vec3(0.0, -0.86, 0.05), Vec3(0.0, -0.02, 0.10)),
                   Bone("Head", 0, Vec3(0.0, 0.60, 0.0), Vec3(0.0, 0.20, 0.0)),
                   Bone("LeftHand", 0, Vec3(0.30, 0.40, 0.0), Vec3(0.10, 0.0, 0.0)),
                   Bone("RightHand", 0, Vec3(-0.30, 0.40, 0.0), Vec3(-0.10, 0.0, 0.0))},
                  "figure");
}

TEST(HipJoints, MidHipDropIsAClosedFormOfTheRestPose) {
  const Skeleton s = Figure("LeftUpLeg");
  const HipJoints hips = FindHipJoints(s);
  EXPECT_EQ(hips.left, 1);
  EXPECT_EQ(hips.right, 3);
  EXPECT_NEAR(RestMidHipDropFraction(s), 0.10 / 1.80, 1e-12);
  // Posed: the middle of the hip centres, wherever the root goes.
  VecX frame = VecX::Zero(s.NumChannels());
  frame(0) = 2.0;
  frame(1) = 1.0;
  const SkeletonPose pose = s.ForwardKinematics(frame);
  EXPECT_TRUE(MidHipPosition(pose, hips).isApprox(Vec3(2.0, 0.90, 0.0), 1e-12));
}

TEST(HipJoints, AMissingHipIsNamed) {
  try {
    FindHipJoints(Figure("LeftLeg"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("skeleton 'figure': no joint for the left hip"), std::string::npos) << e.what();
  }
}

TEST(HipJoints, Cmu35MidHipLiesAboutSevenPercentBelowTheRoot) {
  const Skeleton s = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  const HipJoints hips = FindHipJoints(s);
  EXPECT_EQ(s.joint(hips.left).name, "lfemur");
  EXPECT_EQ(s.joint(hips.right).name, "rfemur");
  // The ASF's lhipjoint: direction y -0.716094, length 2.63917 units of
  // 0.0254 / 0.45 m: 0.1067 m down. Over a standing height of 1.5 to 1.7 m
  // (the rest pose's head top to toe tip) that is 0.063 to 0.071.
  const double drop_m = 0.716094 * 2.63917 * 0.0254 / 0.45;
  const double f = RestMidHipDropFraction(s);
  EXPECT_GT(f, drop_m / 1.7);
  EXPECT_LT(f, drop_m / 1.5);
}

}  // namespace
}  // namespace hgpt
