// The left/right mirror and the mirror-aware MPJPE (docs/design.md 5: The
// mirror a side view cannot see): closed forms on made-up points, CMU's
// twins, and on a real walk that the mirror of a pose is the pose half a
// gait cycle on, which is why a side view cannot tell them apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/eval/metrics.h"
#include "core/eval/tracking_eval.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/features.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

TEST(Mirror, ClosedFormOnThreePoints) {
  // Columns: left, right, middle; twins 1, 0, 2.
  const std::vector<int> twin = {1, 0, 2};
  Eigen::Matrix3Xd p(3, 3);
  p << 0.2, -0.3, 0.05,  //
      1.0, 0.9, 1.5,     //
      0.1, -0.2, 0.0;
  const Eigen::Matrix3Xd m = MirrorLeftRight(p, twin);
  // The right point's mirror goes to the left column, x negated.
  EXPECT_TRUE(m.col(0).isApprox(Eigen::Vector3d(0.3, 0.9, -0.2)));
  EXPECT_TRUE(m.col(1).isApprox(Eigen::Vector3d(-0.2, 1.0, 0.1)));
  EXPECT_TRUE(m.col(2).isApprox(Eigen::Vector3d(-0.05, 1.5, 0.0)));
  EXPECT_TRUE(MirrorLeftRight(m, twin).isApprox(p));  // twice: the pose back
  // The mirror of the truth scores 0; the truth itself too.
  EXPECT_NEAR(MirrorAwarePointErrorM(m, p, twin), 0.0, 1e-15);
  EXPECT_NEAR(MirrorAwarePointErrorM(p, p, twin), 0.0, 1e-15);
  // Otherwise the smaller of the two plain errors.
  Eigen::Matrix3Xd e = p;
  e(1, 0) += 0.1;  // 0.1 m off at one point of three
  EXPECT_NEAR(MirrorAwarePointErrorM(e, p, twin), 0.1 / 3.0, 1e-12);
  EXPECT_NEAR(MirrorAwarePointErrorM(e, p, twin),
              std::min(MeanPointErrorM(e, p), MeanPointErrorM(MirrorLeftRight(e, twin), p)), 1e-15);
  // Twins that are not pairs are refused.
  EXPECT_THROW(MirrorLeftRight(p, {1, 2, 0}), std::invalid_argument);
  EXPECT_THROW(MirrorLeftRight(p, {0, 1}), std::invalid_argument);
}

TEST(Mirror, CmuTwinsPairLeftWithRight) {
  const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  const std::vector<int> twin = LeftRightTwins(sk);
  ASSERT_EQ(static_cast<int>(twin.size()), sk.NumJoints());
  int pairs = 0;
  for (int j = 0; j < sk.NumJoints(); ++j) {
    EXPECT_EQ(twin[twin[j]], j) << sk.joint(j).name;
    if (twin[j] == j) continue;
    ++pairs;
    const std::string& a = sk.joint(j).name;
    const std::string& b = sk.joint(twin[j]).name;
    EXPECT_EQ(a.substr(1), b.substr(1));
    EXPECT_NE(a[0], b[0]);
  }
  // hipjoint, femur, tibia, foot, toes, clavicle, humerus, radius, wrist,
  // hand, fingers, thumb: 12 pairs, 24 joints.
  EXPECT_EQ(pairs, 24);
  int lowerback = -1;
  for (int j = 0; j < sk.NumJoints(); ++j)
    if (sk.joint(j).name == "lowerback") lowerback = j;
  ASSERT_GE(lowerback, 0);
  EXPECT_EQ(twin[lowerback], lowerback);  // an "l" that is not a side
}

TEST(Mirror, AWalkersMirrorIsTheWalkHalfAGaitCycleOn) {
  const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  const Motion walk = Subsample(ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk), 30.0);
  const FeatureSet f = ExtractFeatures(walk);
  const std::vector<int> twin = LeftRightTwins(sk);
  const int t = 20;
  const Eigen::Matrix3Xd pose = JointTipsRelativeToPelvis(sk, f, f.y_all.row(t).transpose());
  // In the heading frame the hips lie side by side along x.
  int lhip = -1, rhip = -1;
  for (int j = 0; j < sk.NumJoints(); ++j) {
    if (sk.joint(j).name == "lhipjoint") lhip = j;
    if (sk.joint(j).name == "rhipjoint") rhip = j;
  }
  ASSERT_GE(lhip, 0);
  ASSERT_GE(rhip, 0);
  const Eigen::Vector3d across = pose.col(lhip) - pose.col(rhip);
  EXPECT_GT(std::abs(across.x()), 0.9 * across.norm());
  const Eigen::Matrix3Xd mirror = MirrorLeftRight(pose, twin);
  double best_mirror = std::numeric_limits<double>::infinity(), plain_there = 0.0;
  int best_lag = -1;
  for (int lag = 8; lag <= 25 && t + lag < walk.NumFrames(); ++lag) {
    const Eigen::Matrix3Xd later = JointTipsRelativeToPelvis(sk, f, f.y_all.row(t + lag).transpose());
    const double e = MeanPointErrorM(mirror, later);
    if (e < best_mirror) {
      best_mirror = e;
      best_lag = lag;
      plain_there = MeanPointErrorM(pose, later);
    }
  }
  // Measured: 40 mm at 17 frames (0.57 s), against 232 mm for the pose
  // itself there and 234 mm between the pose and its own mirror.
  EXPECT_GE(best_lag, 12);  // half a walking cycle: 0.4-0.73 s
  EXPECT_LE(best_lag, 22);
  EXPECT_LT(best_mirror, 0.06);
  EXPECT_GT(plain_there, 3.0 * best_mirror);
  EXPECT_GT(MeanPointErrorM(mirror, pose), 3.0 * best_mirror);
}

}  // namespace
}  // namespace hgpt
