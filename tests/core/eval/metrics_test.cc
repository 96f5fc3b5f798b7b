#include "core/eval/metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace hgpt {
namespace {

TEST(Metrics, RmsAngleErrorClosedFormAndWrap) {
  MatX a(2, 2), b(2, 2);
  a << 10, 179, 0, -170;
  b << 13, -179, 4, 170;
  // Differences: -3, -2 (wrapped 358), -4, 20 (wrapped -340).
  EXPECT_NEAR(RmsAngleErrorDeg(a, b), std::sqrt((9.0 + 4.0 + 16.0 + 400.0) / 4.0), 1e-12);
  EXPECT_NEAR(RmsAngleErrorDeg(a, b, {0}), std::sqrt((9.0 + 16.0) / 2.0), 1e-12);
  EXPECT_NEAR(MeanAbsAngleErrorDeg(a, b), (3.0 + 2.0 + 4.0 + 20.0) / 4.0, 1e-12);
  EXPECT_THROW(RmsAngleErrorDeg(a, MatX(3, 2)), std::invalid_argument);
}

TEST(Metrics, MovingColumnsSkipsConstants) {
  MatX d(3, 3);
  d << 1, 7.125, 0, 2, 7.125, 0, 3, 7.125, 1e-3;
  EXPECT_EQ(MovingColumns(d), (std::vector<int>{0, 2}));
}

TEST(Metrics, ViewAndPointErrors) {
  EXPECT_NEAR(MeanViewErrorDeg({{0, 0}, {90, 0}}, {{10, 0}, {90, 30}}), 20.0, 1e-9);
  Eigen::Matrix3Xd p = Eigen::Matrix3Xd::Zero(3, 2), q = Eigen::Matrix3Xd::Zero(3, 2);
  q(0, 0) = 3;
  q(1, 0) = 4;
  EXPECT_NEAR(MeanPointErrorM(p, q), 2.5, 1e-12);
  const MeanSpread s = Summarize({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.stddev, std::sqrt(5.0 / 3.0), 1e-12);
  // Sample std over sqrt(n): sqrt(5/3) / 2 for four values; none for one.
  EXPECT_NEAR(s.StandardError(), std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
  EXPECT_EQ(Summarize({7.0}).StandardError(), 0.0);
}

TEST(Metrics, ProcrustesErrorIgnoresASimilarityTransformAndMatchesAClosedForm) {
  Eigen::Matrix3Xd truth(3, 5);
  truth << 0, 1, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 0, 1, 1;
  // Rotated, scaled and moved: PA-MPJPE 0, MPJPE large.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3Xd moved = ((1.7 * r) * truth).colwise() + Eigen::Vector3d(0.3, -2.0, 5.0);
  EXPECT_LT(ProcrustesPointErrorM(moved, truth), 1e-9);
  EXPECT_GT(MeanPointErrorM(moved, truth), 1.0);
  // Two points pulled apart symmetrically about the centroid of 4 coplanar
  // ones: the best similarity transform shrinks them back only partly.
  Eigen::Matrix3Xd square(3, 4), wide(3, 4);
  square << -1, 1, 1, -1, -1, -1, 1, 1, 0, 0, 0, 0;
  wide = square;
  wide.row(0) *= 2.0;  // a 4 x 2 rectangle against a 2 x 2 square
  // Scale s on the rectangle (no rotation helps): residual per point
  // sqrt((2s - 1)^2 + (s - 1)^2), minimised at s = 3/5: sqrt(1/25 + 4/25).
  EXPECT_NEAR(ProcrustesPointErrorM(wide, square), std::sqrt(5.0) / 5.0, 1e-9);
  EXPECT_THROW(ProcrustesPointErrorM(truth.leftCols(2), truth.leftCols(2)), std::invalid_argument);
}

TEST(Metrics, MotionLabelScoresCountSettledFramesAndSwitchDelays) {
  // Truth: 0 x 6, 1 x 6, 0 x 4. The estimate follows the first switch after
  // 2 frames and the second after 1, with one wrong frame at the start.
  const std::vector<int> truth{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0};
  const std::vector<int> est{1, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 0, 0, 0};
  const MotionLabelScore s = ScoreMotionLabels(est, truth, 3);
  EXPECT_EQ(s.scored, 16);
  EXPECT_NEAR(s.accuracy, 12.0 / 16.0, 1e-12);
  EXPECT_EQ(s.switches, 2);
  EXPECT_NEAR(s.mean_frames_to_switch, (2.0 + 1.0) / 2.0, 1e-12);
  // Settled: frames 3-5, 9-11 and 15: all right.
  EXPECT_EQ(s.settled, 7);
  EXPECT_NEAR(s.settled_accuracy, 1.0, 1e-12);
  // Unknown truth frames are not scored; a switch never followed counts its segment.
  const MotionLabelScore never = ScoreMotionLabels({0, 0, 0, 0}, {-1, 0, 1, 1}, 0);
  EXPECT_EQ(never.scored, 3);
  EXPECT_EQ(never.switches, 1);
  EXPECT_NEAR(never.mean_frames_to_switch, 2.0, 1e-12);
  EXPECT_THROW(ScoreMotionLabels({0}, {0, 1}, 0), std::invalid_argument);
}

FrameObservation Points(std::initializer_list<std::pair<int, Vec2>> seen) {
  FrameObservation o;
  for (const auto& [j, p] : seen) {
    o.points_px[j] = p;
    o.visible[j] = true;
    o.confidence[j] = 1.0;
  }
  return o;
}

TEST(Metrics, DetectionErrorTakesTheBetterLeftRightAssignment) {
  const FrameObservation truth = Points({{kHeadIndex, {100, 50}},
                                         {kLeftHandIndex, {80, 120}},
                                         {kRightHandIndex, {120, 120}},
                                         {kLeftFootIndex, {90, 200}},
                                         {kPelvisIndex, {100, 110}}});
  // Hands swapped and each 5 px off (3-4-5); the head 1 px off; the one foot
  // found is labelled right while the truth has only the left foot in view,
  // so the swap matches it to the left foot, 2 px off.
  const FrameObservation det = Points({{kHeadIndex, {101, 50}},
                                       {kLeftHandIndex, {123, 124}},
                                       {kRightHandIndex, {83, 124}},
                                       {kRightFootIndex, {90, 202}},
                                       {kPelvisIndex, {100, 110}}});
  DetectionError e;
  AccumulateDetectionError(det, truth, &e);
  EXPECT_EQ(e.truth_visible, 5);
  EXPECT_EQ(e.matched, 5);
  EXPECT_EQ(e.spurious, 0);
  EXPECT_NEAR(e.sum_px, 1.0 + 5.0 + 5.0 + 2.0 + 0.0, 1e-12);
  EXPECT_NEAR(e.max_px, 5.0, 1e-12);
  EXPECT_NEAR(e.MeanPx(), 13.0 / 5.0, 1e-12);
  EXPECT_NEAR(e.Recall(), 1.0, 1e-12);

  // Straight labels when they are better; a point with no true point in the
  // image is spurious; a second frame accumulates.
  const FrameObservation det2 = Points({{kLeftHandIndex, {80, 121}}, {kRightHandIndex, {120, 119}}, {kLeftFootIndex, {0, 0}}});
  FrameObservation truth2 = truth;
  truth2.visible[kLeftFootIndex] = false;
  AccumulateDetectionError(det2, truth2, &e);
  EXPECT_EQ(e.truth_visible, 9);
  EXPECT_EQ(e.matched, 7);
  EXPECT_EQ(e.spurious, 1);
  EXPECT_NEAR(e.sum_px, 15.0, 1e-12);
  EXPECT_NEAR(e.Recall(), 7.0 / 9.0, 1e-12);
}

}  // namespace
}  // namespace hgpt
