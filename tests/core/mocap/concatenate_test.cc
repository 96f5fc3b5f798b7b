// ConcatenateMotions (core/mocap/concatenate.h) on a real CMU walk cut in two:
// the later part keeps its own shape, only turned and moved; the junction
// repeats the last step; a blend fades over the overlap.
#include "core/mocap/concatenate.h"

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/features.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

class ConcatenateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    walk_ = Subsample(ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk), 30.0);
    a_ = walk_;
    a_.frames = walk_.frames.topRows(40).eval();
    b_ = walk_;
    b_.frames = walk_.frames.middleRows(40, walk_.NumFrames() - 40).eval();
  }
  Motion walk_, a_, b_;
};

TEST_F(ConcatenateTest, WithoutABlendTheFirstPartIsUnchangedAndTheSecondKeepsItsShape) {
  const ConcatenatedMotion c = ConcatenateMotions({a_, b_}, 0);
  ASSERT_EQ(c.motion.NumFrames(), walk_.NumFrames());
  EXPECT_EQ(c.part_start, (std::vector<int>{0, 40}));
  const FeatureSet whole = ExtractFeatures(walk_);
  const FeatureSet joined = ExtractFeatures(c.motion);
  for (int i = 0; i < c.motion.NumFrames(); ++i) {
    EXPECT_EQ(c.part_of_frame[i], i < 40 ? 0 : 1);
    // Body angles (heading removed) are the part's own.
    for (int k = 0; k < whole.y_all.cols(); ++k)
      ASSERT_NEAR(WrapDeg180(joined.y_all(i, k) - whole.y_all(i, k)), 0.0, 1e-6) << "frame " << i << " col " << k;
  }
  for (int i = 0; i < 40; ++i) EXPECT_TRUE(c.motion.frames.row(i).isApprox(walk_.frames.row(i), 1e-9));
  // The later part moved rigidly: distances between its root positions hold.
  for (int i = 41; i < c.motion.NumFrames(); ++i) {
    const double d_orig = (whole.root[i].position_m - whole.root[40].position_m).norm();
    const double d_join = (joined.root[i].position_m - joined.root[40].position_m).norm();
    EXPECT_NEAR(d_join, d_orig, 1e-6);
  }
  // Its first frame is one repeated step after the last of the first part.
  const Vec3 step = joined.root[39].position_m - joined.root[38].position_m;
  Vec3 expected = joined.root[39].position_m + step;
  expected.y() = whole.root[40].position_m.y();
  EXPECT_LT((joined.root[40].position_m - expected).norm(), 1e-6);
  EXPECT_NEAR(joined.root[40].heading_deg - joined.root[39].heading_deg,
              joined.root[39].heading_deg - joined.root[38].heading_deg, 1e-6);
}

TEST_F(ConcatenateTest, ABlendOverlapsAndFadesTheAngles) {
  const int blend = 6;
  const ConcatenatedMotion c = ConcatenateMotions({a_, b_}, blend);
  ASSERT_EQ(c.motion.NumFrames(), walk_.NumFrames() - blend);
  EXPECT_EQ(c.part_start[1], 40 - blend);
  const FeatureSet fa = ExtractFeatures(a_);
  const FeatureSet fb = ExtractFeatures(b_);
  const FeatureSet joined = ExtractFeatures(c.motion);
  for (int i = 0; i < blend; ++i) {
    const int k = 40 - blend + i;
    const double w = (i + 1.0) / (blend + 1.0);
    EXPECT_EQ(c.part_of_frame[k], w >= 0.5 ? 1 : 0);
    for (int col = 0; col < fa.y_all.cols(); ++col) {
      const double want = fa.y_all(k, col) + w * WrapDeg180(fb.y_all(i, col) - fa.y_all(k, col));
      // The root's columns go through a blended heading and back (its yaw
      // and tilt do not separate exactly): 0.1 deg; the rest exactly.
      const bool root = fa.names[col].rfind("root.", 0) == 0;
      ASSERT_NEAR(WrapDeg180(joined.y_all(k, col) - want), 0.0, root ? 0.1 : 1e-6) << "frame " << k << " col " << col;
    }
  }
  // After the blend the later part's own angles.
  for (int i = blend; i < b_.NumFrames(); ++i)
    for (int col = 0; col < fb.y_all.cols(); ++col)
      ASSERT_NEAR(WrapDeg180(joined.y_all(40 - blend + i, col) - fb.y_all(i, col)), 0.0, 1e-6);
}

TEST_F(ConcatenateTest, PartsThatCannotBeJoinedAreRefused) {
  Motion fast = b_;
  fast.fps = 60.0;
  EXPECT_THROW(ConcatenateMotions({a_, fast}, 0), InputError);
  Motion tiny = b_;
  tiny.frames = b_.frames.topRows(3).eval();
  EXPECT_THROW(ConcatenateMotions({a_, tiny}, 4), InputError);
  const Skeleton other = ReadAsf(testing::DataPath("mocap/cmu/07.asf"));
  const Motion walk07 = Subsample(ReadAmc(testing::DataPath("mocap/cmu/07_01.amc"), other), 30.0);
  // Same channels, another subject's bones.
  EXPECT_THROW(ConcatenateMotions({a_, walk07}, 0), InputError);
  EXPECT_THROW(ConcatenateMotions({}, 0), std::invalid_argument);
  EXPECT_THROW(ConcatenateMotions({a_}, -1), std::invalid_argument);
}

}  // namespace
}  // namespace hgpt
