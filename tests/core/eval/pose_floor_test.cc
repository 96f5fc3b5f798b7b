// The pose floor of eval rows (docs/design.md: Subjects): zero on the
// training frames themselves, the minimum over motions, unmoved by where
// the walker stands, and errors for frames it does not have.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "core/eval/pose_floor.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/features.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

// A set holding only training data (no models are needed for the floor).
HierarchicalModelSet DataOnlySet(const Motion& motion, int first, int count) {
  Motion part = motion;
  part.frames = motion.frames.middleRows(first, count).eval();
  const FeatureSet f = ExtractFeatures(part);
  HierarchicalModelSet set;
  set.skeleton = motion.skeleton;
  set.layout = f;
  set.y_all = f.y_all;
  set.sequence_lengths = {count};
  return set;
}

class PoseFloor : public ::testing::Test {
 protected:
  void SetUp() override {
    const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    walk_ = Subsample(ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk), 30.0);
  }
  Motion walk_;
};

TEST_F(PoseFloor, IsZeroOnTheTrainingFramesAndPositiveBeyondThem) {
  const HierarchicalModelSet set = DataOnlySet(walk_, 0, 40);
  for (double e : PoseFloorErrorsM(set, set.skeleton, walk_, 0, 40)) EXPECT_NEAR(e, 0.0, 1e-9);
  // Frames 40-59 are not in the set: a walk repeats, so they come near, but
  // not to zero.
  for (double e : PoseFloorErrorsM(set, set.skeleton, walk_, 40, 20)) {
    EXPECT_GT(e, 1e-4);
    EXPECT_LT(e, 0.05);
  }
}

TEST_F(PoseFloor, OverSeveralMotionsIsTheLeastOfEachMotionsFloor) {
  HierarchicalModelSet a = DataOnlySet(walk_, 0, 15);
  const HierarchicalModelSet b = DataOnlySet(walk_, 20, 15);
  const std::vector<double> fa = PoseFloorErrorsM(a, a.skeleton, walk_, 0, walk_.NumFrames());
  const std::vector<double> fb = PoseFloorErrorsM(b, b.skeleton, walk_, 0, walk_.NumFrames());
  HierarchicalModelSet both = a;
  both.motion_label = "first";
  HierarchicalModelSet second = b;
  second.motion_label = "second";
  both.other_motions.push_back(second);
  const std::vector<double> f = PoseFloorErrorsM(both, both.skeleton, walk_, 0, walk_.NumFrames());
  ASSERT_EQ(f.size(), fa.size());
  int from_b = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    EXPECT_DOUBLE_EQ(f[i], std::min(fa[i], fb[i]));
    from_b += fb[i] < fa[i];
  }
  EXPECT_GT(from_b, 0);  // the second motion does take part
}

TEST_F(PoseFloor, DoesNotDependOnWhereTheWalkerIs) {
  const HierarchicalModelSet set = DataOnlySet(walk_, 0, 30);
  Motion moved = walk_;
  // The root's translation channels shifted by 3 m and -1.5 m (frames are in metres).
  const Joint& root = moved.skeleton.joint(0);
  int shifted = 0;
  for (size_t c = 0; c < root.channels.size(); ++c) {
    const int col = root.first_channel + static_cast<int>(c);
    if (root.channels[c] == ChannelKind::kTx) moved.frames.col(col).array() += 3.0, ++shifted;
    if (root.channels[c] == ChannelKind::kTz) moved.frames.col(col).array() -= 1.5, ++shifted;
  }
  ASSERT_EQ(shifted, 2);
  const std::vector<double> f0 = PoseFloorErrorsM(set, set.skeleton, walk_, 30, 20);
  const std::vector<double> f1 = PoseFloorErrorsM(set, set.skeleton, moved, 30, 20);
  for (size_t i = 0; i < f0.size(); ++i) EXPECT_NEAR(f0[i], f1[i], 1e-9);
}

TEST_F(PoseFloor, FramesOutsideTheMotionOrAnEmptySetAreErrors) {
  const HierarchicalModelSet set = DataOnlySet(walk_, 0, 10);
  EXPECT_THROW(PoseFloorErrorsM(set, set.skeleton, walk_, walk_.NumFrames() - 5, 10), std::invalid_argument);
  EXPECT_THROW(PoseFloorErrorsM(set, set.skeleton, walk_, -1, 5), std::invalid_argument);
  HierarchicalModelSet empty = set;
  empty.y_all.resize(0, set.y_all.cols());
  EXPECT_THROW(PoseFloorErrorsM(empty, empty.skeleton, walk_, 0, 5), std::invalid_argument);
}

}  // namespace
}  // namespace hgpt
