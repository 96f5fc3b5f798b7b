#include "core/mocap/skeleton.h"

#include <gtest/gtest.h>

#include <array>
#include <random>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "tests/test_data.h"
#include "tests/core/mocap/mocap_test_util.h"

namespace hgpt {
namespace {

using K = ChannelKind;

TEST(AxisRotation, IsRightHanded) {
  // +90 about Z takes +X to +Y; about X takes +Y to +Z; about Y takes +Z to +X.
  EXPECT_TRUE((AxisRotation(K::kRz, 90) * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  EXPECT_TRUE((AxisRotation(K::kRx, 90) * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));
  EXPECT_TRUE((AxisRotation(K::kRy, 90) * Vec3::UnitZ()).isApprox(Vec3::UnitX(), 1e-12));
}

TEST(EulerFromRotation, RecomposesForEveryAxisOrder) {
  std::mt19937 rng(::testing::UnitTest::GetInstance()->random_seed());
  std::uniform_real_distribution<double> angle(-179.0, 179.0);
  const std::array<std::array<K, 3>, 6> orders = {{{K::kRx, K::kRy, K::kRz},
                                                   {K::kRx, K::kRz, K::kRy},
                                                   {K::kRy, K::kRx, K::kRz},
                                                   {K::kRy, K::kRz, K::kRx},
                                                   {K::kRz, K::kRx, K::kRy},
                                                   {K::kRz, K::kRy, K::kRx}}};
  for (const auto& order : orders) {
    const std::vector<K> order_v(order.begin(), order.end());
    for (int t = 0; t < 200; ++t) {
      const std::vector<double> a = {angle(rng), angle(rng) / 2.0, angle(rng)};
      const Mat3 r = ComposeRotation(order_v, a);
      const Vec3 e = EulerFromRotation(r, order);
      EXPECT_LE(std::abs(e(1)), 90.0 + 1e-9);
      EXPECT_TRUE(ComposeRotation(order_v, {e(0), e(1), e(2)}).isApprox(r, 1e-12));
      // |a1| < 90 here, so the principal solution is the input itself.
      EXPECT_NEAR(e(0), a[0], 1e-8);
      EXPECT_NEAR(e(1), a[1], 1e-8);
      EXPECT_NEAR(e(2), a[2], 1e-8);
    }
  }
}

TEST(EulerFromRotation, StaysNearTheReferenceAcross180) {
  const std::array<K, 3> zyx = {K::kRz, K::kRy, K::kRx};
  const std::vector<K> zyx_v(zyx.begin(), zyx.end());
  Vec3 previous(170.0, 10.0, -20.0);
  for (double z = 170.0; z < 560.0; z += 7.0) {
    const Vec3 e = EulerFromRotation(ComposeRotation(zyx_v, {z, 10.0, -20.0}), zyx, &previous);
    EXPECT_NEAR(e(0), z, 1e-8);  // unwrapped past 180 and 360: no jump
    EXPECT_NEAR(e(1), 10.0, 1e-8);
    EXPECT_NEAR(e(2), -20.0, 1e-8);
    previous = e;
  }
  // Through gimbal lock (middle angle 90) the product is still exact.
  const Vec3 ref(30.0, 85.0, 10.0);
  const Mat3 r = ComposeRotation(zyx_v, {30.0, 90.0, 10.0});
  const Vec3 e = EulerFromRotation(r, zyx, &ref);
  EXPECT_TRUE(ComposeRotation(zyx_v, {e(0), e(1), e(2)}).isApprox(r, 1e-9));
}

// A two-bone chain with a pre-rotation, checked by hand.
Skeleton TwoBoneChain() {
  Joint root;
  root.name = "root";
  root.channels = {K::kTx, K::kTy, K::kTz, K::kRy};
  root.rotation_order = {K::kRy};
  root.tip_offset_m = Vec3(0, 1, 0);
  Joint arm;
  arm.name = "arm";
  arm.parent = 0;
  arm.offset_m = Vec3(0, 1, 0);
  arm.pre_rotation = AxisRotation(K::kRz, -90);  // its +Y points along the parent's +X
  arm.tip_offset_m = Vec3(0, 2, 0);
  arm.channels = {K::kRx, K::kRz};
  arm.rotation_order = {K::kRz, K::kRx};
  return Skeleton({root, arm}, "chain");
}

TEST(Skeleton, ChannelsAndLabels) {
  const Skeleton s = TwoBoneChain();
  EXPECT_EQ(s.NumChannels(), 6);
  EXPECT_EQ(s.joint(1).first_channel, 4);
  EXPECT_EQ(s.ChannelLabel(3), "root.ry");
  EXPECT_EQ(s.ChannelLabel(5), "arm.rz");
  EXPECT_EQ(s.FindJoint("arm"), 1);
  EXPECT_EQ(s.FindJoint("Arm"), -1);
  EXPECT_EQ(s.ChannelIndex(1, K::kRx), 4);
  EXPECT_EQ(s.ChannelIndex(1, K::kRy), -1);
  EXPECT_EQ(s.Children(0), std::vector<int>{1});
}

TEST(Skeleton, ForwardKinematicsByHand) {
  const Skeleton s = TwoBoneChain();
  VecX frame(6);
  frame << 1, 2, 3, 90, 0, 0;  // root at (1,2,3) turned 90 about Y; arm at rest
  SkeletonPose pose = s.ForwardKinematics(frame);
  EXPECT_TRUE(pose.position_m[0].isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(pose.position_m[1].isApprox(Vec3(1, 3, 3)));
  // Arm +Y = parent +X = world -Z after the 90-degree turn: tip 2 m along -Z.
  EXPECT_TRUE(pose.tip_m[1].isApprox(Vec3(1, 3, 1), 1e-12)) << pose.tip_m[1].transpose();
  // rz = 180 after the -90 pre-rotation: the arm frame is Rz(90), tip along -X.
  frame << 0, 0, 0, 0, 0, 180;
  s.ForwardKinematics(frame, &pose);  // the allocation-free overload reuses storage
  EXPECT_TRUE(pose.tip_m[1].isApprox(Vec3(-2, 1, 0), 1e-12)) << pose.tip_m[1].transpose();
}

TEST(Skeleton, RejectsJointsOutOfOrder) {
  Joint a;
  a.name = "a";
  Joint b;
  b.name = "b";
  b.parent = 2;
  EXPECT_THROW(Skeleton({a, b}), std::invalid_argument);
  Joint c;
  c.name = "c";
  c.channels = {K::kRx};  // rotation channel missing from rotation_order
  EXPECT_THROW(Skeleton({c}), std::invalid_argument);
}

// docs/design.md: Subjects. CMU's subjects share joints and axes (their
// bones differ): 35 against 07 and against the two other skeletons in
// assets/ (02, 16), whose walks and jogs train the several-subject set; a
// changed axis or a renamed joint is named.
TEST(SameJointsAndAxes, HoldsForCmuSubjectsAndNamesTheFirstDifference) {
  const Skeleton a = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  std::string why;
  for (const char* other : {"02", "16"}) {
    const Skeleton o = ReadAsf(testing::DataPath(std::string("mocap/cmu/") + other + ".asf"));
    EXPECT_TRUE(SameJointsAndAxes(a, o, &why)) << other << ": " << why;
    EXPECT_FALSE(SameSkeleton(a, o)) << other;
  }
  const Skeleton b = ReadAsf(testing::DataPath("mocap/cmu/07.asf"));
  EXPECT_TRUE(SameJointsAndAxes(a, b, &why)) << why;
  EXPECT_FALSE(SameSkeleton(a, b));  // the bones do differ
  std::vector<Joint> joints = b.joints();
  int femur = -1;
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == "lfemur") femur = static_cast<int>(j);
  ASSERT_GE(femur, 0);
  joints[femur].pre_rotation = AxisRotation(ChannelKind::kRx, 5.0) * joints[femur].pre_rotation;
  EXPECT_FALSE(SameJointsAndAxes(a, Skeleton(joints), &why));
  EXPECT_EQ(why, "joint lfemur has other axes");
  joints = b.joints();
  joints[femur].name = "leftfemur";
  EXPECT_FALSE(SameJointsAndAxes(a, Skeleton(joints), &why));
  EXPECT_NE(why.find("lfemur against leftfemur"), std::string::npos) << why;
}

TEST(WithBoneLengthsOf, TakesTheBodysLengthsAndKeepsTheModelsDirections) {
  const Skeleton model = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  const Skeleton body = ReadAsf(testing::DataPath("mocap/cmu/07.asf"));
  const Skeleton out = WithBoneLengthsOf(model, body, "07.asf");
  ASSERT_EQ(out.NumJoints(), model.NumJoints());
  ASSERT_EQ(out.NumChannels(), model.NumChannels());
  int differing = 0;
  for (int j = 0; j < model.NumJoints(); ++j) {
    const Joint& m = model.joint(j);
    const Joint& o = out.joint(j);
    const Joint* b = nullptr;
    for (const Joint& c : body.joints())
      if (c.name == m.name) b = &c;
    ASSERT_NE(b, nullptr) << m.name;
    EXPECT_EQ(o.parent, m.parent);
    EXPECT_EQ(o.channels, m.channels);
    EXPECT_TRUE(o.pre_rotation.isApprox(m.pre_rotation));
    EXPECT_NEAR(o.offset_m.norm(), b->offset_m.norm(), 1e-12) << m.name;
    EXPECT_NEAR(o.tip_offset_m.norm(), b->tip_offset_m.norm(), 1e-12) << m.name;
    if (m.tip_offset_m.norm() > 1e-9) {
      EXPECT_NEAR(o.tip_offset_m.normalized().dot(m.tip_offset_m.normalized()), 1.0, 1e-12) << m.name;
    }
    differing += std::abs(o.tip_offset_m.norm() - m.tip_offset_m.norm()) > 1e-3;
  }
  EXPECT_GT(differing, 10);  // subjects 07 and 35 differ in most bones
  // Its own lengths change nothing.
  const Skeleton same = WithBoneLengthsOf(model, model, "35.asf");
  for (int j = 0; j < model.NumJoints(); ++j)
    EXPECT_LT((same.joint(j).tip_offset_m - model.joint(j).tip_offset_m).norm(), 1e-12);
  // A body without one of the model's joints is refused by name.
  std::vector<Joint> fewer = body.joints();
  fewer.back().name = "not_a_joint";
  try {
    WithBoneLengthsOf(model, Skeleton(fewer, "x"), "x.bvh");
    FAIL() << "a missing joint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.bvh"), std::string::npos) << e.what();
  }
}

TEST(Subsample, KeepsEveryFourthFrameFrom120To30) {
  const Motion& walk = testing::Walk35();
  std::vector<int> kept;
  const Motion sub = Subsample(walk, 30.0, &kept);
  EXPECT_DOUBLE_EQ(sub.fps, 30.0);
  ASSERT_EQ(sub.NumFrames(), (358 + 3) / 4);
  ASSERT_EQ(kept.size(), static_cast<size_t>(sub.NumFrames()));
  for (int i = 0; i < sub.NumFrames(); ++i) {
    EXPECT_EQ(kept[i], 4 * i);
    EXPECT_EQ(sub.frames.row(i), walk.frames.row(4 * i));
  }
  EXPECT_EQ(Subsample(walk, 120.0).NumFrames(), 358);
  EXPECT_EQ(Subsample(walk, 60.0).NumFrames(), 179);
  EXPECT_THROW(Subsample(walk, 0.0), OptionsError);
}

}  // namespace
}  // namespace hgpt
