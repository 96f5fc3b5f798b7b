#include "core/tracking/likelihood.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace hgpt {
namespace {

FrameObservation MakeObservation(const Extremities2D& rel, const Vec2& pelvis) {
  FrameObservation obs;
  for (int j = 0; j < kNumExtremities; ++j) {
    obs.points_px[j] = pelvis + rel.col(j);
    obs.visible[j] = true;
    obs.confidence[j] = 1.0;
  }
  obs.points_px[kPelvisIndex] = pelvis;
  obs.visible[kPelvisIndex] = true;
  obs.confidence[kPelvisIndex] = 1.0;
  return obs;
}

Extremities2D Pose() {
  Extremities2D p;
  p << 0, 20, -25, 12, -10,  //
      -80, -5, 3, 90, 88;
  return p;
}

TEST(Likelihood, ExactPredictionHasZeroLogLikelihood) {
  const Vec2 pelvis(320, 240);
  const LikelihoodTerm t = EvaluateLikelihood(Pose(), MakeObservation(Pose(), pelvis), pelvis, {});
  EXPECT_DOUBLE_EQ(t.log_likelihood, 0.0);
  EXPECT_EQ(t.num_points, 5);
}

TEST(Likelihood, MatchesEquation23ForAKnownResidual) {
  const Vec2 pelvis(10, 10);
  Extremities2D pred = Pose();
  pred(0, 0) += 3.0;
  pred(1, 4) -= 4.0;
  LikelihoodOptions o;
  o.sigma_px = 2.0;
  const LikelihoodTerm t = EvaluateLikelihood(pred, MakeObservation(Pose(), pelvis), pelvis, o);
  EXPECT_DOUBLE_EQ(t.sum_sq_px, 25.0);
  EXPECT_DOUBLE_EQ(t.log_likelihood, -25.0 / 8.0);
}

TEST(Likelihood, InvariantToLeftRightSwapsOfHandsAndOfFeet) {
  const Vec2 pelvis(100, 50);
  Extremities2D pred = Pose();
  pred(0, 1) += 1.5;  // a small residual so the value is not trivially zero
  const FrameObservation obs = MakeObservation(Pose(), pelvis);
  const double base = EvaluateLikelihood(pred, obs, pelvis, {}).log_likelihood;
  FrameObservation swapped = obs;
  std::swap(swapped.points_px[1], swapped.points_px[2]);
  std::swap(swapped.points_px[3], swapped.points_px[4]);
  const LikelihoodTerm t = EvaluateLikelihood(pred, swapped, pelvis, {});
  EXPECT_DOUBLE_EQ(t.log_likelihood, base);
  EXPECT_TRUE(t.hands_swapped);
  EXPECT_TRUE(t.feet_swapped);
  LikelihoodOptions strict;
  strict.swap_hands = strict.swap_feet = false;
  EXPECT_LT(EvaluateLikelihood(pred, swapped, pelvis, strict).log_likelihood, base - 1.0);
}

TEST(Likelihood, MissingPointsChangeItOnlyThroughThePointsPresent) {
  const Vec2 pelvis(0, 0);
  FrameObservation obs = MakeObservation(Pose(), pelvis);
  obs.visible[3] = false;
  Extremities2D pred = Pose();
  const double with_truth = EvaluateLikelihood(pred, obs, pelvis, {}).log_likelihood;
  pred(0, 3) += 1000.0;  // a wild prediction for the missing point changes nothing
  pred(1, 3) -= 500.0;
  const LikelihoodTerm t = EvaluateLikelihood(pred, obs, pelvis, {});
  EXPECT_DOUBLE_EQ(t.log_likelihood, with_truth);
  EXPECT_EQ(t.num_points, 4);
  // The missing point's stored pixel value is ignored too.
  obs.points_px[3] = Vec2(1e9, -1e9);
  EXPECT_DOUBLE_EQ(EvaluateLikelihood(pred, obs, pelvis, {}).log_likelihood, with_truth);
}

TEST(Likelihood, NoPointsObservedGivesZeroForEveryPrediction) {
  FrameObservation obs;
  const LikelihoodTerm t = EvaluateLikelihood(Pose(), obs, Vec2(5, 5), {});
  EXPECT_EQ(t.log_likelihood, 0.0);
  EXPECT_EQ(t.num_points, 0);
}

TEST(Likelihood, FreePelvisIgnoresATranslationAndEqualsTheBestOffset) {
  const Vec2 pelvis(50, 60);
  Extremities2D pred = Pose();
  pred(0, 2) += 2.0;
  pred(1, 0) -= 1.0;
  FrameObservation obs = MakeObservation(Pose(), pelvis);
  obs.visible[kPelvisIndex] = false;
  const double free = EvaluateLikelihoodFreePelvis(pred, obs, {}).log_likelihood;
  // Shifting every observation leaves it unchanged.
  FrameObservation shifted = obs;
  for (auto& p : shifted.points_px) p += Vec2(37, -11);
  EXPECT_NEAR(EvaluateLikelihoodFreePelvis(pred, shifted, {}).log_likelihood, free, 1e-9);
  // It equals the fixed-pelvis value at the least-squares pelvis (brute force).
  double best = -1e300;
  for (double dx = -2; dx <= 2; dx += 0.01) {
    for (double dy = -2; dy <= 2; dy += 0.01) {
      LikelihoodOptions strict;
      strict.swap_hands = strict.swap_feet = false;
      best = std::max(best, EvaluateLikelihood(pred, obs, pelvis + Vec2(dx, dy), strict).log_likelihood);
    }
  }
  EXPECT_NEAR(free, best, 1e-3);
  EXPECT_LE(best, free + 1e-12);
}

// docs/design.md: The fitted pelvis. The free pelvis's translation is where
// the fit puts the model's pelvis: for an exact shape shifted by t, t; with a
// pelvis 12 px off among five exact points, 12 / 6 px (the weighted mean of
// the six residuals); the anchored form puts it at the anchor.
TEST(Likelihood, TheFitSaysWhereItPutsThePelvis) {
  const Vec2 pelvis(200, 100);
  FrameObservation obs = MakeObservation(Pose(), pelvis);
  obs.visible[kPelvisIndex] = false;
  LikelihoodTerm t = EvaluateLikelihoodFreePelvis(Pose(), obs, {});
  ASSERT_TRUE(t.pelvis_px.has_value());
  EXPECT_LT((*t.pelvis_px - pelvis).norm(), 1e-9);
  obs.visible[kPelvisIndex] = true;
  obs.points_px[kPelvisIndex] += Vec2(0, 12);
  t = EvaluateLikelihoodFreePelvis(Pose(), obs, {});
  EXPECT_LT((*t.pelvis_px - (pelvis + Vec2(0, 2))).norm(), 1e-9);
  // With confidences the mean is weighted: a pelvis of confidence 0.5 among
  // points of 1 moves it by 12 * 0.5 / 5.5.
  LikelihoodOptions relative;
  relative.confidence_relative = true;
  obs.confidence[kPelvisIndex] = 0.5;
  t = EvaluateLikelihoodFreePelvis(Pose(), obs, relative);
  EXPECT_LT((*t.pelvis_px - (pelvis + Vec2(0, 12 * 0.5 / 5.5))).norm(), 1e-9);
  const Vec2 anchor(190, 95);
  EXPECT_EQ(*EvaluateLikelihood(Pose(), obs, anchor, {}).pelvis_px, anchor);
  for (int j = 0; j < kNumTrackedPoints; ++j) obs.visible[j] = false;
  EXPECT_FALSE(EvaluateLikelihoodFreePelvis(Pose(), obs, {}).pelvis_px.has_value());
}

TEST(Likelihood, FreePelvisCountsAnObservedPelvisAsOneMoreShapePoint) {
  const Vec2 pelvis(200, 100);
  FrameObservation obs = MakeObservation(Pose(), pelvis);
  // Exact shape: zero whatever the translation.
  EXPECT_NEAR(EvaluateLikelihoodFreePelvis(Pose(), obs, {}).log_likelihood, 0.0, 1e-9);
  // A pelvis 12 px off spreads over six points: the residual sum is
  // 144 * (1 - 1/6) = 120, not the 5 * 144 an anchored pelvis would cost.
  obs.points_px[kPelvisIndex] += Vec2(0, 12);
  EXPECT_NEAR(EvaluateLikelihoodFreePelvis(Pose(), obs, {}).sum_sq_px, 120.0, 1e-9);
  EXPECT_NEAR(EvaluateLikelihood(Pose(), obs, obs.points_px[kPelvisIndex], {}).sum_sq_px, 5 * 144.0, 1e-9);
}

TEST(Likelihood, OptionsCheckNamesTheField) {
  LikelihoodOptions o;
  o.sigma_px = 0;
  std::string err;
  EXPECT_FALSE(o.Check(&err));
  EXPECT_NE(err.find("sigma_px"), std::string::npos);
}


// Confidences as weights (docs/design.md: Point confidences).
FrameObservation WithConfidences(FrameObservation obs, const std::array<double, kNumTrackedPoints>& c) {
  obs.confidence = c;
  return obs;
}

TEST(LikelihoodConfidence, WeighsEachSquaredResidualByItsConfidence) {
  const Vec2 pelvis(10, 10);
  Extremities2D pred = Pose();
  pred(0, 0) += 3.0;  // head residual 3
  pred(1, 4) -= 4.0;  // right-foot residual 4
  const FrameObservation obs = WithConfidences(MakeObservation(Pose(), pelvis), {0.5, 1, 1, 1, 0.25, 1});
  LikelihoodOptions o;
  o.sigma_px = 2.0;
  o.swap_hands = o.swap_feet = false;
  o.confidence_relative = false;
  const LikelihoodTerm t = EvaluateLikelihood(pred, obs, pelvis, o);
  EXPECT_DOUBLE_EQ(t.sum_sq_px, 0.5 * 9.0 + 0.25 * 16.0);
  EXPECT_DOUBLE_EQ(t.sum_weight, 0.5 + 1 + 1 + 1 + 0.25);
  EXPECT_DOUBLE_EQ(t.log_likelihood, -(0.5 * 9.0 + 0.25 * 16.0) / 8.0);
  o.confidence_power = 2.0;  // sigma / c
  EXPECT_DOUBLE_EQ(EvaluateLikelihood(pred, obs, pelvis, o).sum_sq_px, 0.25 * 9.0 + 0.0625 * 16.0);
  // Relative weights: the same terms times n / W = 5 / 3.75.
  o.confidence_power = 1.0;
  o.confidence_relative = true;
  const LikelihoodTerm r = EvaluateLikelihood(pred, obs, pelvis, o);
  EXPECT_DOUBLE_EQ(r.sum_sq_px, (0.5 * 9.0 + 0.25 * 16.0) * 5.0 / 3.75);
  EXPECT_DOUBLE_EQ(r.sum_weight, 5.0);
}

TEST(LikelihoodConfidence, PowerZeroIsTheUnweightedEquationWhateverTheConfidences) {
  const Vec2 pelvis(-5, 40);
  Extremities2D pred = Pose();
  pred(0, 1) += 2.0;
  pred(1, 3) -= 7.0;
  const FrameObservation sure = MakeObservation(Pose(), pelvis);
  const FrameObservation unsure = WithConfidences(sure, {0.1, 0.0, 0.7, 0.3, 0.9, 0.2});
  LikelihoodOptions flat;
  flat.confidence_power = 0.0;
  EXPECT_DOUBLE_EQ(EvaluateLikelihood(pred, unsure, pelvis, flat).log_likelihood,
                   EvaluateLikelihood(pred, sure, pelvis, {}).log_likelihood);
  EXPECT_DOUBLE_EQ(EvaluateLikelihoodFreePelvis(pred, unsure, flat).log_likelihood,
                   EvaluateLikelihoodFreePelvis(pred, sure, {}).log_likelihood);
}

TEST(LikelihoodConfidence, AbsoluteWeightsScaleTheLogLikelihoodAndRelativeOnesDoNot) {
  const Vec2 pelvis(3, 4);
  Extremities2D pred = Pose();
  pred(0, 2) += 5.0;
  pred(1, 0) -= 1.5;
  pred(0, 4) += 2.5;
  const std::array<double, kNumTrackedPoints> c = {0.9, 0.4, 0.8, 0.6, 1.0, 0.5};
  std::array<double, kNumTrackedPoints> half;
  for (int j = 0; j < kNumTrackedPoints; ++j) half[j] = 0.5 * c[j];
  const FrameObservation a = WithConfidences(MakeObservation(Pose(), pelvis), c);
  const FrameObservation b = WithConfidences(a, half);
  LikelihoodOptions absolute;
  absolute.confidence_relative = false;
  EXPECT_NEAR(EvaluateLikelihood(pred, b, pelvis, absolute).log_likelihood,
              0.5 * EvaluateLikelihood(pred, a, pelvis, absolute).log_likelihood, 1e-12);
  EXPECT_NEAR(EvaluateLikelihoodFreePelvis(pred, b, absolute).log_likelihood,
              0.5 * EvaluateLikelihoodFreePelvis(pred, a, absolute).log_likelihood, 1e-12);
  LikelihoodOptions relative;
  relative.confidence_relative = true;
  EXPECT_NEAR(EvaluateLikelihood(pred, b, pelvis, relative).log_likelihood,
              EvaluateLikelihood(pred, a, pelvis, relative).log_likelihood, 1e-12);
  EXPECT_NEAR(EvaluateLikelihoodFreePelvis(pred, b, relative).log_likelihood,
              EvaluateLikelihoodFreePelvis(pred, a, relative).log_likelihood, 1e-12);
  // Equal confidences, relative: exactly the unweighted equation.
  const FrameObservation even = WithConfidences(a, {0.3, 0.3, 0.3, 0.3, 0.3, 0.3});
  LikelihoodOptions flat;
  flat.confidence_power = 0.0;
  EXPECT_NEAR(EvaluateLikelihoodFreePelvis(pred, even, relative).log_likelihood,
              EvaluateLikelihoodFreePelvis(pred, a, flat).log_likelihood, 1e-12);
}

TEST(LikelihoodConfidence, FreePelvisTakesTheWeightedBestTranslation) {
  // Reference: sum_j w_j |r_j - t|^2 minimised over t by Newton steps from
  // t = 0 on the explicit residuals (a quadratic: one step is exact), and
  // no other t on a ring around it does better.
  Extremities2D pred = Pose();
  pred(0, 0) += 6.0;
  pred(1, 1) -= 3.0;
  pred(0, 3) += 9.0;
  const Vec2 pelvis(50, 60);
  const std::array<double, kNumTrackedPoints> c = {0.9, 0.2, 0.6, 1.0, 0.3, 0.5};
  const FrameObservation obs = WithConfidences(MakeObservation(Pose(), pelvis), c);
  LikelihoodOptions o;
  o.swap_hands = o.swap_feet = false;
  o.confidence_relative = false;
  std::vector<Vec2> r;
  std::vector<double> w;
  for (int j = 0; j < kNumExtremities; ++j) {
    r.push_back(obs.points_px[j] - pred.col(j));
    w.push_back(c[j]);
  }
  r.push_back(obs.points_px[kPelvisIndex]);  // the pelvis predicted at the origin
  w.push_back(c[kPelvisIndex]);
  const auto cost = [&](const Vec2& t) {
    double s = 0.0;
    for (size_t k = 0; k < r.size(); ++k) s += w[k] * (r[k] - t).squaredNorm();
    return s;
  };
  Vec2 grad = Vec2::Zero();
  double hess = 0.0;  // the Hessian is 2 W I
  for (size_t k = 0; k < r.size(); ++k) {
    grad -= 2.0 * w[k] * r[k];
    hess += 2.0 * w[k];
  }
  const Vec2 t_star = -grad / hess;
  const double reference = cost(t_star);
  for (int a = 0; a < 16; ++a) {
    const double ang = a * 0.3926990817;
    EXPECT_GT(cost(t_star + 0.1 * Vec2(std::cos(ang), std::sin(ang))), reference);
  }
  const LikelihoodTerm t = EvaluateLikelihoodFreePelvis(pred, obs, o);
  EXPECT_NEAR(t.sum_sq_px, reference, 1e-9 * reference);
  // An unweighted fit lands elsewhere: the weights do move the translation.
  o.confidence_power = 0.0;
  EXPECT_GT(std::abs(EvaluateLikelihoodFreePelvis(pred, obs, o).sum_sq_px - reference), 1.0);
}

TEST(LikelihoodConfidence, ASwapCarriesEachObservationsConfidenceWithIt) {
  const Vec2 pelvis(0, 0);
  Extremities2D pred = Pose();
  pred(0, 1) += 4.0;
  pred(1, 3) += 2.0;
  const FrameObservation obs = WithConfidences(MakeObservation(Pose(), pelvis), {1, 0.3, 0.8, 0.6, 0.2, 1});
  FrameObservation swapped = obs;
  std::swap(swapped.points_px[1], swapped.points_px[2]);
  std::swap(swapped.confidence[1], swapped.confidence[2]);
  std::swap(swapped.points_px[3], swapped.points_px[4]);
  std::swap(swapped.confidence[3], swapped.confidence[4]);
  EXPECT_DOUBLE_EQ(EvaluateLikelihood(pred, swapped, pelvis, {}).log_likelihood,
                   EvaluateLikelihood(pred, obs, pelvis, {}).log_likelihood);
}

TEST(LikelihoodConfidence, AllZeroConfidencesGiveZero) {
  const Vec2 pelvis(1, 2);
  Extremities2D pred = Pose();
  pred(0, 0) += 30.0;
  const FrameObservation obs = WithConfidences(MakeObservation(Pose(), pelvis), {0, 0, 0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(EvaluateLikelihood(pred, obs, pelvis, {}).log_likelihood, 0.0);
  EXPECT_DOUBLE_EQ(EvaluateLikelihoodFreePelvis(pred, obs, {}).log_likelihood, 0.0);
}

TEST(LikelihoodConfidence, OptionsCheckRejectsABadPower) {
  LikelihoodOptions o;
  std::string err;
  o.confidence_power = -1.0;
  EXPECT_FALSE(o.Check(&err));
  EXPECT_NE(err.find("confidence_power"), std::string::npos);
  o.confidence_power = std::nan("");
  EXPECT_FALSE(o.Check(&err));
}

// docs/design.md: The camera along the ray.
TEST(FrameRay, GoesThroughThePelvisElseTheMeanOfTheExtremitiesSeen) {
  FrameObservation obs = MakeObservation(Pose(), Vec2(400.0, 300.0));
  const Vec2 c(320.0, 240.0);
  std::optional<FrameRay> ray = RayOfFrame(obs, 500.0, c);
  ASSERT_TRUE(ray.has_value());
  EXPECT_EQ(ray->anchor_px, Vec2(400.0, 300.0));
  EXPECT_NEAR(ray->RayLength(), std::hypot(1.0, 100.0 / 500.0), 1e-12);
  obs.visible[kPelvisIndex] = false;
  obs.visible[kLeftHandIndex] = false;
  ray = RayOfFrame(obs, 500.0, c);
  ASSERT_TRUE(ray.has_value());
  Vec2 mean = Vec2::Zero();
  for (int j : {kHeadIndex, kRightHandIndex, kLeftFootIndex, kRightFootIndex}) mean += obs.points_px[j] / 4.0;
  EXPECT_LT((ray->anchor_px - mean).norm(), 1e-12);
  for (int j = 0; j < kNumExtremities; ++j) obs.visible[j] = false;
  EXPECT_FALSE(RayOfFrame(obs, 500.0, c).has_value());
}

TEST(FrameRay, TheVirtualCameraMapsTheVisiblePointsAndDropsWhatItCannotSee) {
  FrameObservation obs = MakeObservation(Pose(), Vec2(600.0, 100.0));
  obs.visible[kLeftHandIndex] = false;
  obs.points_px[kLeftFootIndex] = Vec2(-6000.0, 100.0);  // about 96 degrees from the pelvis's ray
  const FrameRay ray = *RayOfFrame(obs, 500.0, Vec2(320.0, 240.0));
  const RayCamera camera = ray.CameraAt(20.0);
  const FrameObservation seen = SeenBy(obs, camera);
  EXPECT_LT((seen.points_px[kPelvisIndex] - Vec2(320.0, 240.0)).norm(), 1e-9);
  EXPECT_FALSE(seen.visible[kLeftHandIndex]);
  EXPECT_FALSE(seen.visible[kLeftFootIndex]);
  for (int j : {kHeadIndex, kRightHandIndex, kRightFootIndex}) {
    ASSERT_TRUE(seen.visible[j]);
    Vec2 back;
    ASSERT_TRUE(camera.FromVirtual(seen.points_px[j], &back));
    EXPECT_LT((back - obs.points_px[j]).norm(), 1e-9);
    EXPECT_EQ(seen.confidence[j], obs.confidence[j]);
  }
}

}  // namespace
}  // namespace hgpt

