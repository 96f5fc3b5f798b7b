// The view posterior's modes and the motion cue (docs/design.md 4.1), each
// against values worked out by hand.
#include "core/tracking/view_modes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/common/error.h"
#include "core/geometry/pinhole.h"
#include "core/tracking/view_prior.h"

namespace hgpt {
namespace {

TEST(ViewModes, TwoClustersGiveTheirWeightsMeansAndSpreads) {
  // A heavy particle at 270; two at 80 and 100 (mean 90, each 10 deg from
  // it); a crumb at 0 below min_weight.
  const std::vector<ViewAngles> views{{80.0, 0.0}, {270.0, 0.0}, {100.0, 0.0}, {0.0, 0.0}};
  const std::vector<double> w{0.2, 0.6, 0.2, 0.001};
  ViewModeOptions o;
  o.radius_deg = 25.0;
  const std::vector<ViewMode> m = ClusterViewModes(views, w, o);
  ASSERT_EQ(m.size(), 2u);
  const double total = 1.001;
  EXPECT_NEAR(m[0].view.theta_deg, 270.0, 1e-9);
  EXPECT_NEAR(m[0].weight, 0.6 / total, 1e-12);
  EXPECT_NEAR(m[0].spread_deg, 0.0, 1e-6);
  EXPECT_EQ(m[0].num_particles, 1);
  EXPECT_NEAR(m[1].view.theta_deg, 90.0, 1e-9);
  EXPECT_NEAR(m[1].view.phi_deg, 0.0, 1e-9);
  EXPECT_NEAR(m[1].weight, 0.4 / total, 1e-12);
  EXPECT_NEAR(m[1].spread_deg, 10.0, 1e-9);
  EXPECT_EQ(m[1].num_particles, 2);
  // A radius under the 20 deg between 80 and 100 splits them.
  o.radius_deg = 15.0;
  const std::vector<ViewMode> split = ClusterViewModes(views, w, o);
  ASSERT_EQ(split.size(), 3u);
  EXPECT_NEAR(split[1].view.theta_deg, 80.0, 1e-9);  // the earlier of the equal weights seeds first
  EXPECT_NEAR(split[2].view.theta_deg, 100.0, 1e-9);
  o.max_modes = 1;
  EXPECT_EQ(ClusterViewModes(views, w, o).size(), 1u);
}

TEST(ViewModes, ElevationSpreadAndWrapAroundZero) {
  // 350 and 10 deg are 20 deg apart across the seam; the mean is 0 there.
  const std::vector<ViewAngles> views{{350.0, 0.0}, {10.0, 0.0}, {0.0, 30.0}};
  const std::vector<double> w{1.0, 1.0, 0.0};
  ViewModeOptions o;
  const std::vector<ViewMode> m = ClusterViewModes(views, w, o);
  // The zero-weight particle, 30 deg away, is a mode of its own, below min_weight: not reported.
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(WrapDeg180(m[0].view.theta_deg), 0.0, 1e-9);
  EXPECT_NEAR(m[0].spread_deg, 10.0, 1e-9);
}

TEST(ViewModes, BadInputThrows) {
  ViewModeOptions o;
  EXPECT_THROW(ClusterViewModes({{0.0, 0.0}}, {1.0, 2.0}, o), std::invalid_argument);
  EXPECT_THROW(ClusterViewModes({{0.0, 0.0}}, {-1.0}, o), std::invalid_argument);
  EXPECT_THROW(ClusterViewModes({{0.0, 0.0}}, {0.0}, o), std::invalid_argument);
  o.radius_deg = 0.0;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("radius_deg"), std::string::npos) << error;
}

// docs/design.md: The pose estimate. Two gait phases half a cycle apart: the
// plain weighted mean lies between them, the heaviest mode is the heavier
// phase's own mean.
TEST(LatentModes, TheHeaviestModeIsTheHeavierClustersMeanNotTheMeanBetween) {
  // Cluster A (total 0.55): (0,0,0) and (1,0,0) with 0.30 and 0.25; cluster
  // B (0.45): three points about (10,0,0), one heavier than any of A's.
  const std::vector<LatentPoint> x{{0, 0, 0}, {10, 1, 0}, {1, 0, 0}, {10, -1, 0}, {11, 0, 0}};
  const std::vector<double> w{0.30, 0.35, 0.25, 0.05, 0.05};
  const LatentMode m = HeaviestLatentMode(x, w, 3.0);
  // B seeds first (0.35 is the heaviest particle) but A outweighs it.
  EXPECT_NEAR(m.weight, 0.55, 1e-12);
  EXPECT_EQ(m.num_particles, 2);
  EXPECT_NEAR(m.mean.x(), 0.25 / 0.55, 1e-12);
  EXPECT_NEAR(m.mean.y(), 0.0, 1e-12);
  // A radius that takes everything gives the weighted mean of all (eq. 16).
  const LatentMode all = HeaviestLatentMode(x, w, 100.0);
  LatentPoint mean = LatentPoint::Zero();
  for (size_t i = 0; i < x.size(); ++i) mean += w[i] * x[i];
  EXPECT_EQ(all.num_particles, 5);
  EXPECT_NEAR(all.weight, 1.0, 1e-12);
  EXPECT_NEAR((all.mean - mean).norm(), 0.0, 1e-12);
  // Unnormalised weights, and the particles in another order, change nothing.
  std::vector<LatentPoint> xr(x.rbegin(), x.rend());
  std::vector<double> wr(w.rbegin(), w.rend());
  for (double& v : wr) v *= 7.0;
  const LatentMode again = HeaviestLatentMode(xr, wr, 3.0);
  EXPECT_NEAR((again.mean - m.mean).norm(), 0.0, 1e-12);
  EXPECT_NEAR(again.weight, m.weight, 1e-12);
}

TEST(LatentModes, ZeroWeightsAreIgnoredAndBadInputThrows) {
  // The zero-weight point lies within the radius but is not a member.
  const LatentMode m = HeaviestLatentMode({{0, 0, 0}, {4, 0, 0}, {2, 0, 0}}, {1.0, 0.0, 1.0}, 5.0);
  EXPECT_EQ(m.num_particles, 2);
  EXPECT_NEAR(m.mean.x(), 1.0, 1e-12);
  EXPECT_THROW(HeaviestLatentMode({{0, 0, 0}}, {1.0, 2.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(HeaviestLatentMode({{0, 0, 0}}, {-1.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(HeaviestLatentMode({{0, 0, 0}}, {0.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(HeaviestLatentMode({{0, 0, 0}}, {1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(HeaviestLatentMode({{0, 0, 0}}, {1.0}, 1.0, 0), std::invalid_argument);
}

TEST(LatentModes, TheSearchStopsAfterMaxModes) {
  // The heaviest particle (0.35) seeds the first mode (0.45 in all); the
  // heavier mode (0.55) would be the second.
  const std::vector<LatentPoint> x{{0, 0, 0}, {10, 1, 0}, {1, 0, 0}, {10, -1, 0}, {11, 0, 0}};
  const std::vector<double> w{0.30, 0.35, 0.25, 0.05, 0.05};
  EXPECT_NEAR(HeaviestLatentMode(x, w, 3.0, 1).weight, 0.45, 1e-12);
  EXPECT_NEAR(HeaviestLatentMode(x, w, 3.0, 2).weight, 0.55, 1e-12);
}

TEST(ViewPrior, MirrorsAreTheViewsThatLookAlike) {
  EXPECT_NEAR(FrontBackMirror({30.0, 10.0}).theta_deg, 150.0, 1e-12);
  EXPECT_NEAR(FrontBackMirror({30.0, 10.0}).phi_deg, -10.0, 1e-12);
  EXPECT_NEAR(FrontBackMirror({0.0, 10.0}).theta_deg, 180.0, 1e-12);
  EXPECT_NEAR(FrontBackMirror({90.0, 10.0}).theta_deg, 90.0, 1e-12);
  EXPECT_NEAR(LeftRightMirror({90.0, 10.0}).theta_deg, 270.0, 1e-12);
  EXPECT_NEAR(LeftRightMirror({30.0, -5.0}).theta_deg, 330.0, 1e-12);
  EXPECT_NEAR(LeftRightMirror({30.0, -5.0}).phi_deg, -5.0, 1e-12);
  // From theta and 180 - theta the projection of a point differs only by the
  // sign of its forward (z) component in the image: the same picture of a
  // body that is mirrored front to back.
  const Mat23 a = ProjectionRows({30.0, 0.0}), b = ProjectionRows({150.0, 0.0});
  EXPECT_NEAR(a(0, 0), -b(0, 0), 1e-12);  // u of the left axis flips ...
  EXPECT_NEAR(a(0, 2), b(0, 2), 1e-12);   // ... u of the forward axis stays
}

TEST(ViewPrior, TheElevationPriorTellsAFrontBackMirrorPairApart) {
  AutoViewOptions o;  // floor -5 deg, sigma 10 deg
  // At or above the floor: no penalty; below: the half-Gaussian's log.
  EXPECT_EQ(ElevationLogPrior(o, {180.0, 15.0}), 0.0);
  EXPECT_EQ(ElevationLogPrior(o, {10.0, -5.0}), 0.0);
  EXPECT_NEAR(ElevationLogPrior(o, {0.0, -15.0}), -0.5 * 1.0 * 1.0, 1e-12);
  EXPECT_NEAR(ElevationLogPrior(o, {0.0, -35.0}), -0.5 * 3.0 * 3.0, 1e-12);
  // A mirror pair (theta, phi), (180 - theta, -phi) with the camera above:
  // the view with the camera above wins, whichever side it is.
  for (const ViewAngles v : {ViewAngles{180.0, 15.0}, ViewAngles{40.0, 20.0}, ViewAngles{135.0, 30.0}}) {
    EXPECT_GT(ElevationLogPrior(o, v), ElevationLogPrior(o, FrontBackMirror(v))) << v.theta_deg;
  }
  // Off: sigma 0.
  o.elevation_sigma_deg = 0.0;
  EXPECT_EQ(ElevationLogPrior(o, {0.0, -60.0}), 0.0);
  // Options are checked.
  std::string error;
  o.elevation_sigma_deg = -1.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("elevation_sigma_deg"), std::string::npos) << error;
  o.elevation_sigma_deg = 10.0;
  o.elevation_floor_deg = 95.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("elevation_floor_deg"), std::string::npos) << error;
}

TEST(ViewPrior, LeastSquaresSlopeOfALine) {
  EXPECT_NEAR(LeastSquaresSlope({{0.0, 3.0}, {1.0, 5.0}, {2.0, 7.0}, {4.0, 11.0}}), 2.0, 1e-12);
  EXPECT_EQ(LeastSquaresSlope({{1.0, 3.0}}), 0.0);
  EXPECT_EQ(LeastSquaresSlope({{1.0, 3.0}, {1.0, 4.0}}), 0.0);
}

TEST(ViewPrior, FitSlopeGivesTheTextbookStandardError) {
  // By hand: mean x 1.5, mean y 4, Sxx 5, Sxy 11, slope 2.2; residuals 0.3,
  // 0.1, -1.1, 0.7, RSS 1.8; SE = sqrt(1.8 / 2 / 5).
  const SlopeFit fit = FitSlope({{0.0, 1.0}, {1.0, 3.0}, {2.0, 4.0}, {3.0, 8.0}});
  EXPECT_NEAR(fit.slope, 2.2, 1e-12);
  EXPECT_NEAR(fit.std_error, std::sqrt(0.18), 1e-12);
  EXPECT_NEAR(FitSlope({{0.0, 3.0}, {1.0, 5.0}, {2.0, 7.0}}).std_error, 0.0, 1e-12);  // on the line
  EXPECT_TRUE(std::isinf(FitSlope({{0.0, 3.0}, {1.0, 5.0}}).std_error));           // nothing left over
  EXPECT_TRUE(std::isinf(FitSlope({{1.0, 3.0}, {1.0, 4.0}, {1.0, 5.0}}).std_error));  // one x
  // Monte Carlo: lines with Gaussian noise of std sigma on y; the mean of
  // SE^2 is sigma^2 / Sxx (s^2 is unbiased), and the spread of the fitted
  // slopes is sigma / sqrt(Sxx).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 2.0);
  const std::vector<double> xs = {0.0, 0.1, 0.2, 0.3, 0.4};  // Sxx = 0.1
  double mean_se2 = 0.0, mean_b = 0.0, mean_b2 = 0.0;
  const int trials = 20000;
  for (int k = 0; k < trials; ++k) {
    std::vector<Vec2> samples;
    for (double x : xs) samples.emplace_back(x, 5.0 - 3.0 * x + noise(rng));
    const SlopeFit f = FitSlope(samples);
    mean_se2 += f.std_error * f.std_error / trials;
    mean_b += f.slope / trials;
    mean_b2 += f.slope * f.slope / trials;
  }
  EXPECT_NEAR(mean_se2, 4.0 / 0.1, 0.03 * 40.0);
  EXPECT_NEAR(std::sqrt(mean_b2 - mean_b * mean_b), std::sqrt(40.0), 0.03 * std::sqrt(40.0));
  EXPECT_NEAR(mean_b, -3.0, 0.2);
}

// docs/design.md: The rates' own noise. The left walker of the next test,
// its pelvis (and head, so the torso keeps its length) jittered by +-6 px
// every other frame: the lateral rate's standard error joins its sigma.
TEST(ViewPrior, MotionCueWeighsEachRateByItsOwnNoise) {
  MotionCueOptions o;
  o.enabled = true;
  o.window_s = 10.0 / 30.0;
  MotionCueOptions off = o;
  off.slope_noise = false;
  MotionCue cue(o, Vec3(0.0, 0.0, 0.045 * 30.0), 1000.0), plain(off, Vec3(0.0, 0.0, 0.045 * 30.0), 1000.0);
  for (int t = 0; t < 10; ++t) {
    FrameObservation obs;
    const double u = 400.0 - 9.0 * t + (t % 2 == 0 ? 6.0 : -6.0);
    obs.visible[kPelvisIndex] = obs.visible[kHeadIndex] = true;
    obs.points_px[kPelvisIndex] = Vec2(u, 240.0);
    obs.points_px[kHeadIndex] = Vec2(u, 120.0);
    obs.time_ns = static_cast<int64_t>(t * 1e9 / 30.0);
    for (MotionCue* c : {&cue, &plain}) {
      c->AddObservation(obs);
      c->AddScale(200.0);
    }
  }
  ASSERT_TRUE(cue.Active());
  EXPECT_GT(cue.LateralRateErrorPx(), 10.0);  // px per s: the jitter is large for a third of a second
  EXPECT_NEAR(cue.VerticalRateErrorPx(), 0.0, 1e-9);
  EXPECT_NEAR(cue.LogScaleRateError(), 0.0, 1e-9);
  // theta = 270 predicts lateral +1 (units of 1.35 m/s at 200 px/m), no
  // depth or vertical rate; the speed ratio clamps at 1 / 1.6.
  const double unit = 200.0 * 1.35;
  const double seen = cue.LateralRatePx() / unit, se = cue.LateralRateErrorPx() / unit;
  const double r = seen - 1.0 / 1.6;
  EXPECT_NEAR(cue.LogFactor({270.0, 0.0}, 200.0), -0.5 * r * r / (0.35 * 0.35 + se * se), 1e-9);
  EXPECT_NEAR(plain.LogFactor({270.0, 0.0}, 200.0), -0.5 * r * r / (0.35 * 0.35), 1e-9);
  // On a clean walk the standard errors are 0 and the option changes nothing.
  MotionCue clean(o, Vec3(0.0, 0.0, 0.045 * 30.0), 1000.0), clean_plain(off, Vec3(0.0, 0.0, 0.045 * 30.0), 1000.0);
  for (int t = 0; t < 10; ++t) {
    FrameObservation obs;
    obs.visible[kPelvisIndex] = obs.visible[kHeadIndex] = true;
    obs.points_px[kPelvisIndex] = Vec2(400.0 - 9.0 * t, 240.0);
    obs.points_px[kHeadIndex] = Vec2(400.0 - 9.0 * t, 120.0);
    obs.time_ns = static_cast<int64_t>(t * 1e9 / 30.0);
    for (MotionCue* c : {&clean, &clean_plain}) {
      c->AddObservation(obs);
      c->AddScale(200.0);
    }
  }
  EXPECT_NEAR(clean.LogFactor({270.0, 0.0}, 200.0), clean_plain.LogFactor({270.0, 0.0}, 200.0), 1e-9);
}

TEST(ViewPrior, MotionCueTellsALeftWalkerFromARightWalker) {
  // Training walk 0.045 m per frame forward at 30 fps; a walker at S = 200 px/m whose
  // pelvis moves 9 px per frame to the image left (u decreasing) at a
  // constant scale: exactly the prediction of theta = 90 (the left side),
  // -S |v| sin(theta).
  MotionCueOptions o;
  o.enabled = true;
  o.window_s = 10.0 / 30.0;
  MotionCue cue(o, Vec3(0.0, 0.0, 0.045 * 30.0), 1000.0);
  for (int t = 0; t < 10; ++t) {
    FrameObservation obs;
    obs.visible[kPelvisIndex] = true;
    obs.points_px[kPelvisIndex] = Vec2(400.0 - 9.0 * t, 240.0);
    obs.visible[kHeadIndex] = true;
    obs.points_px[kHeadIndex] = Vec2(400.0 - 9.0 * t, 120.0);
    obs.time_ns = static_cast<int64_t>(t * 1e9 / 30.0);
    cue.AddObservation(obs);
    cue.AddScale(200.0);
  }
  ASSERT_TRUE(cue.Active());
  EXPECT_NEAR(cue.LateralRatePx(), -9.0 * 30.0, 1e-3);
  EXPECT_NEAR(cue.LogScaleRate(), 0.0, 1e-12);
  EXPECT_NEAR(cue.LogFactor({90.0, 0.0}, 200.0), 0.0, 1e-6);
  // theta = 270 predicts +1; the speed ratio is clamped at 1 / 1.6, so the
  // residual is -1 - 0.625.
  const double r = -1.0 - 1.0 / 1.6;
  EXPECT_NEAR(cue.LogFactor({270.0, 0.0}, 200.0), -0.5 * r * r / (0.35 * 0.35), 1e-6);
  // Front (0) predicts no lateral motion and an approach: d ln S = v / R =
  // 0.045 / 5 per frame; the best speed ratio is clamped at 1/1.6 again.
  const double lateral = -1.0, depth = -1.0 / 1.6;
  EXPECT_NEAR(cue.LogFactor({0.0, 0.0}, 200.0),
              -0.5 * (lateral * lateral / (0.35 * 0.35) + depth * depth / (0.6 * 0.6)), 1e-6);
  // A walker standing still gives no cue.
  MotionCue still(o, Vec3(0.0, 0.0, 0.045 * 30.0), 1000.0);
  for (int t = 0; t < 10; ++t) {
    FrameObservation obs;
    obs.visible[kPelvisIndex] = true;
    obs.points_px[kPelvisIndex] = Vec2(400.0, 240.0);
    obs.visible[kHeadIndex] = true;
    obs.points_px[kHeadIndex] = Vec2(400.0, 120.0);
    obs.time_ns = static_cast<int64_t>(t * 1e9 / 30.0);
    still.AddObservation(obs);
    still.AddScale(200.0);
  }
  EXPECT_FALSE(still.Active());
  EXPECT_EQ(still.LogFactor({270.0, 0.0}, 200.0), 0.0);
}

// docs/design.md: The pelvis off the optical axis. A level pinhole camera,
// pitched down at a point beside the walker; the pelvis moves along its
// heading. The rates PredictImageRates gives at the relative view must be
// the ones the camera's projection gives by central differences: du/dt of
// the pelvis and d ln S/dt, S = f / Z.
Mat3 YawDeg(double deg) { return Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitY()).toRotationMatrix(); }

TEST(ViewPrior, PredictedImageRatesAreAPinholeCamerasOffTheAxis) {
  const double f = 579.0;
  const Vec3 velocity_heading(0.05, 0.0, 1.3);  // m/s: forward, a little left
  int cases = 0;
  for (const Vec3& camera_at : {Vec3(0.5, 1.6, 5.0), Vec3(-1.0, 3.5, -4.0), Vec3(2.0, 0.9, 3.0)}) {
    const PinholeCamera camera = PinholeCamera::LookAt(camera_at, Vec3(0.3, 0.9, 0.2), Vec3::UnitY(), f, 640, 480);
    for (const Vec3& pelvis : {Vec3(-1.2, 0.95, 0.4), Vec3(1.5, 0.9, -0.6), Vec3(0.3, 0.9, 0.2)}) {
      for (double heading : {0.0, 70.0, 160.0, 250.0}) {
        const Vec3 velocity = YawDeg(heading) * velocity_heading;
        const double h = 1e-4;
        const Vec2 before = camera.Project(pelvis - h * velocity), after = camera.Project(pelvis + h * velocity);
        const double z_before = camera.ToCamera(pelvis - h * velocity).z(), z_after = camera.ToCamera(pelvis + h * velocity).z();
        const double du = (after.x() - before.x()) / (2 * h), dv = (after.y() - before.y()) / (2 * h);
        const double dlns = (std::log(f / z_after) - std::log(f / z_before)) / (2 * h);
        const ViewAngles view = ViewFromDirection(YawDeg(-heading) * (camera.position_m - pelvis));
        const double s = f / camera.ToCamera(pelvis).z();
        const Vec2 off_axis = (camera.Project(pelvis) - camera.PrincipalPoint()) / f;
        // In pixels: du/dt = S lateral, dv/dt = S vertical, d ln S/dt = depth / Z with Z = f / S.
        const ImageRates rates = PredictImageRates(view, velocity_heading, off_axis);
        EXPECT_NEAR(s * rates.lateral, du, 1e-5 * std::max(1.0, std::abs(du))) << "heading " << heading;
        EXPECT_NEAR(s * rates.vertical, dv, 1e-5 * std::max(1.0, std::abs(dv))) << "heading " << heading;
        EXPECT_NEAR(rates.depth * s / f, dlns, 1e-6 * std::max(1.0, std::abs(dlns))) << "heading " << heading;
        // The log rate of the image length of a short vertical segment at the pelvis, times Z.
        const auto segment_px = [&](const Vec3& p) {
          return (camera.Project(p + Vec3(0.0, 1e-4, 0.0)) - camera.Project(p)).norm();
        };
        const double dlnh = (std::log(segment_px(pelvis + h * velocity)) - std::log(segment_px(pelvis - h * velocity))) / (2 * h);
        EXPECT_NEAR(rates.torso * s / f, dlnh, 1e-3 * std::max(0.1, std::abs(dlnh))) << "heading " << heading;
        // On the axis the off-axis terms vanish: the weak-perspective form.
        const ImageRates on_axis = PredictImageRates(view, velocity_heading, Vec2::Zero());
        const ImageRates weak = PredictImageRates(view, velocity_heading, std::nullopt);
        EXPECT_NEAR(on_axis.lateral, weak.lateral, 1e-9);
        EXPECT_NEAR(on_axis.vertical, weak.vertical, 1e-9);
        EXPECT_NEAR(on_axis.depth, weak.depth, 1e-12);
        EXPECT_NEAR(on_axis.torso, weak.torso, 1e-9);
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 36);
}

// Sixteen frames at 30 fps of a pelvis at pelvis_at(t) and a head 0.55 m
// above it, seen by `camera`, fed to each cue with the true scale f / Z.
// Returns the last pelvis.
Vec3 FeedWalker(const PinholeCamera& camera, const std::function<Vec3(int)>& pelvis_at,
                const std::vector<MotionCue*>& cues) {
  Vec3 pelvis;
  for (int t = 0; t < 16; ++t) {
    pelvis = pelvis_at(t);
    FrameObservation obs;
    obs.visible[kPelvisIndex] = obs.visible[kHeadIndex] = true;
    obs.points_px[kPelvisIndex] = camera.Project(pelvis);
    obs.points_px[kHeadIndex] = camera.Project(pelvis + Vec3(0.0, 0.55, 0.0));
    obs.time_ns = static_cast<int64_t>(t * 1e9 / 30.0);
    const double s = camera.focal_px / camera.ToCamera(pelvis).z();
    for (MotionCue* cue : cues) {
      cue->AddObservation(obs);
      cue->AddScale(s);
    }
  }
  return pelvis;
}

// A walker crossing a static camera's image at constant depth, well off the
// axis: its scale does not change although its view is not a side view.
// Taking the pelvis on the axis explains the constant scale with a pure
// side view; seeing it where it is puts the cue's best view on the true one.
TEST(ViewPrior, MotionCueSeesAPelvisOffTheAxisWithoutBias) {
  const double f = 579.0;
  const PinholeCamera camera = PinholeCamera::LookAt(Vec3(0.0, 0.9, 5.0), Vec3(0.0, 0.9, 0.0), Vec3::UnitY(), f, 640, 480);
  const double speed = 1.3;  // along world +X (the heading 90 deg), to the image right
  MotionCueOptions o;
  o.enabled = true;
  o.window_s = 0.5;
  MotionCue perspective(o, Vec3(0.0, 0.0, speed), f, camera.PrincipalPoint());
  MotionCue on_axis(o, Vec3(0.0, 0.0, speed), f);
  // 18-22 deg right of the axis.
  const Vec3 pelvis = FeedWalker(camera, [&](int t) { return Vec3(1.6 + speed * t / 30.0, 0.9, 0.0); },
                                 {&perspective, &on_axis});
  ASSERT_TRUE(perspective.Active());
  const double s = f / camera.ToCamera(pelvis).z();
  const ViewAngles truth = ViewFromDirection(YawDeg(-90.0) * (camera.position_m - pelvis));
  EXPECT_LT(truth.theta_deg, 250.0);  // about 246 deg (the right side, 24 deg off): not a side view
  // The best azimuth of each cue at the true elevation, on a 1-degree ring.
  const auto best_theta = [&](const MotionCue& cue) {
    double best = -1e300, at = 0.0;
    for (int th = 0; th < 360; ++th) {
      const double l = cue.LogFactor({static_cast<double>(th), truth.phi_deg}, s);
      if (l > best) best = l, at = th;
    }
    return at;
  };
  EXPECT_NEAR(best_theta(perspective), truth.theta_deg, 2.0);
  EXPECT_NEAR(best_theta(on_axis), 270.0, 4.0);  // the bias this removes
  EXPECT_NEAR(perspective.LogFactor(truth, s), 0.0, 0.01);
}

TEST(ViewPrior, MotionCueTellsAnApproachingWalkerFromAReceding) {
  // S (and the head-to-pelvis distance, 0.6 m) grows by 1 % per frame at
  // R = focal / S = 5 m: 0.05 m per frame toward the camera, no lateral
  // motion: the front view.
  MotionCueOptions o;
  o.enabled = true;
  MotionCue cue(o, Vec3(0.0, 0.0, 0.05 * 30.0), 1000.0);
  for (int t = 0; t < 15; ++t) {
    FrameObservation obs;
    obs.visible[kPelvisIndex] = true;
    obs.points_px[kPelvisIndex] = Vec2(320.0, 240.0);
    obs.visible[kHeadIndex] = true;
    obs.points_px[kHeadIndex] = Vec2(320.0, 240.0 - 0.6 * 200.0 * std::exp(0.01 * t));
    obs.time_ns = static_cast<int64_t>(t * 1e9 / 30.0);
    cue.AddObservation(obs);
    cue.AddScale(200.0 * std::exp(0.01 * t));
  }
  ASSERT_TRUE(cue.Active());
  const double s = 200.0 * std::exp(0.01 * 14);
  EXPECT_GT(cue.LogFactor({0.0, 0.0}, s), cue.LogFactor({180.0, 0.0}, s) + 2.0);
}

// docs/design.md: The vertical rate. A camera 3.4 m up looks down at a
// walker who comes towards it: the pelvis moves down the image as it comes.
// The lateral and depth rates cannot tell the elevation (the speed ratio
// absorbs the depth rate's cos phi); the vertical rate can.
TEST(ViewPrior, MotionCueSeesTheElevationOfAnApproachingWalker) {
  const double f = 579.0;
  const PinholeCamera camera = PinholeCamera::LookAt(Vec3(0.0, 3.4, 6.0), Vec3(0.0, 0.9, 1.5), Vec3::UnitY(), f, 640, 480);
  const double speed = 1.3;  // along world +Z, towards the camera: heading 0
  MotionCueOptions with_vertical, without;
  with_vertical.enabled = without.enabled = true;
  without.vertical_sigma = 0.0;
  MotionCue on(with_vertical, Vec3(0.0, 0.0, speed), f, camera.PrincipalPoint());
  MotionCue off(without, Vec3(0.0, 0.0, speed), f, camera.PrincipalPoint());
  const Vec3 pelvis = FeedWalker(camera, [&](int t) { return Vec3(0.0, 0.9, speed * t / 30.0); }, {&on, &off});
  ASSERT_TRUE(on.Active());
  ASSERT_TRUE(off.Active());
  EXPECT_GT(on.VerticalRatePx(), 0.0);  // down the image
  const double s = f / camera.ToCamera(pelvis).z();
  const ViewAngles truth = ViewFromDirection(camera.position_m - pelvis);
  EXPECT_NEAR(truth.theta_deg, 0.0, 1e-9);
  EXPECT_GT(truth.phi_deg, 25.0);  // about 27 deg
  // The best elevation of each cue at the true azimuth, on a 1-degree arc
  // from 0 to 30 deg, and how much the factor varies along it.
  const auto best_phi = [&](const MotionCue& cue, double* spread) {
    double best = -1e300, worst = 1e300, at = 0.0;
    for (int ph = 0; ph <= 30; ++ph) {
      const double l = cue.LogFactor({0.0, static_cast<double>(ph)}, s);
      if (l > best) best = l, at = ph;
      worst = std::min(worst, l);
    }
    *spread = best - worst;
    return at;
  };
  double spread_on = 0.0, spread_off = 0.0;
  // The rates are slopes over the window, so they see the walker about a
  // quarter-metre back, where the elevation was 24 deg.
  EXPECT_NEAR(best_phi(on, &spread_on), truth.phi_deg, 2.5);
  best_phi(off, &spread_off);
  // Without the vertical rate the speed ratio absorbs the depth rate's
  // dependence on the elevation: blind to it over 0-30 deg.
  EXPECT_LT(spread_off, 0.01);
  EXPECT_GT(spread_on, 0.1);  // per frame; the factor is applied every frame
}

// Ten frames at 30 fps of a person at S = 200 px/m whose pelvis and head
// move `px_per_frame` to the image left at a constant scale.
void FeedSidewaysPerson(MotionCue* cue, double px_per_frame) {
  for (int t = 0; t < 10; ++t) {
    FrameObservation obs;
    obs.visible[kPelvisIndex] = obs.visible[kHeadIndex] = true;
    obs.points_px[kPelvisIndex] = Vec2(400.0 - px_per_frame * t, 240.0);
    obs.points_px[kHeadIndex] = Vec2(400.0 - px_per_frame * t, 120.0);
    obs.time_ns = static_cast<int64_t>(t * 1e9 / 30.0);
    cue->AddObservation(obs);
    cue->AddScale(200.0);
  }
}

TEST(ViewPrior, MotionCueComparesEachMotionWithItsOwnSpeed) {
  // A walk of 0.045 m per frame and a jog of 2.5 times that, at 30 fps; a
  // person at S = 200 px/m whose pelvis moves 22.5 px per frame to the image
  // left: the jog seen from theta = 90.
  MotionCueOptions o;
  o.enabled = true;
  o.window_s = 10.0 / 30.0;
  const Vec3 walk(0.0, 0.0, 0.045 * 30.0), jog = 2.5 * walk;
  MotionCue cue(o, std::vector<Vec3>{walk, jog}, 1000.0);
  FeedSidewaysPerson(&cue, 22.5);
  ASSERT_TRUE(cue.Active());
  // The jog particle at the true view fits exactly.
  EXPECT_NEAR(cue.LogFactor({90.0, 0.0}, 200.0, 1), 0.0, 1e-6);
  // The walk particle there sees 2.5 of its speed; the ratio is clamped at
  // 1.6, leaving a lateral residual of -2.5 + 1.6.
  const double r = -2.5 + 1.6;
  EXPECT_NEAR(cue.LogFactor({90.0, 0.0}, 200.0, 0), -0.5 * r * r / (0.35 * 0.35), 1e-6);
  // The order of the motions does not matter: the unit of the rates is the
  // slowest motion's speed whichever index it has.
  MotionCue reversed(o, std::vector<Vec3>{jog, walk}, 1000.0);
  FeedSidewaysPerson(&reversed, 22.5);
  for (const ViewAngles v : {ViewAngles{45.0, 10.0}, ViewAngles{180.0, 0.0}, ViewAngles{300.0, 30.0}}) {
    EXPECT_NEAR(cue.LogFactor(v, 200.0, 1), reversed.LogFactor(v, 200.0, 0), 1e-12);
    EXPECT_NEAR(cue.LogFactor(v, 200.0, 0), reversed.LogFactor(v, 200.0, 1), 1e-12);
  }
  // The jog particle seen from the front (no lateral motion predicted, an
  // approach of 2.5 walking speeds at R = 5 m): lateral -2.5, depth -a 2.5
  // with the ratio clamped at 1 / 1.6, in walking speeds.
  const double front_depth = -2.5 / 1.6;
  EXPECT_NEAR(cue.LogFactor({0.0, 0.0}, 200.0, 1),
              -0.5 * (2.5 * 2.5 / (0.35 * 0.35) + front_depth * front_depth / (0.6 * 0.6)), 1e-6);
  EXPECT_THROW(cue.LogFactor({90.0, 0.0}, 200.0, 2), std::out_of_range);
  EXPECT_THROW(cue.LogFactor({90.0, 0.0}, 200.0, -1), std::out_of_range);
}

TEST(ViewPrior, MotionCueIsActiveFromTheSlowestMotionsSpeed) {
  // 0.4 of the walk's speed is a slow walk, not standing, although it is
  // only 0.16 of the jog's: with both motions the cue is on.
  MotionCueOptions o;
  o.enabled = true;
  o.window_s = 10.0 / 30.0;
  const Vec3 walk(0.0, 0.0, 0.045 * 30.0);
  MotionCue both(o, std::vector<Vec3>{2.5 * walk, walk}, 1000.0), jog_only(o, 2.5 * walk, 1000.0);
  for (MotionCue* c : {&both, &jog_only}) FeedSidewaysPerson(c, 0.4 * 9.0);
  EXPECT_TRUE(both.Active());
  EXPECT_FALSE(jog_only.Active());
  // No motion speed at all: never active.
  MotionCue none(o, std::vector<Vec3>{}, 1000.0);
  EXPECT_FALSE(none.Active());
  EXPECT_THROW(none.LogFactor({90.0, 0.0}, 200.0), std::out_of_range);
}

}  // namespace
}  // namespace hgpt
