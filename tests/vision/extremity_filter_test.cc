// The labeller's per-point constant-velocity Kalman filters and their gate
// (vision/labelling.h; docs/detector.md: Extremities over time), on
// hand-built peaks: a blob 200 px tall, box (100, 50)-(199, 249), centroid
// (150, 150), filled silhouette, as in labelling_test.cc. Offsets are in blob
// heights from the centroid, so 1 px = 0.005.
#include "vision/labelling.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace hgpt::vision {
namespace {

struct Peak {
  double x, y, prominence;
};

DetectorReport Blob(const std::vector<Peak>& peaks) {
  DetectorReport r;
  r.status = DetectionStatus::kOk;
  r.num_blobs = 1;
  r.blob_box = cv::Rect(100, 50, 100, 200);
  r.centroid_px = cv::Point2d(150, 150);
  r.silhouette = cv::Mat::zeros(320, 640, CV_8UC1);
  cv::rectangle(r.silhouette, r.blob_box, cv::Scalar(255), cv::FILLED);
  for (const Peak& p : peaks) {
    StarPeak s;
    s.point_px = cv::Point2d(p.x, p.y);
    s.distance_px = std::hypot(s.point_px.x - r.centroid_px.x, s.point_px.y - r.centroid_px.y);
    s.prominence_px = p.prominence;
    r.peaks.push_back(s);
  }
  return r;
}

FrameObservation Label(ExtremityLabeller& labeller, const std::vector<Peak>& peaks) {
  FrameObservation o;
  labeller.Label(Blob(peaks), &o);
  return o;
}

// The filter of one coordinate, written out: state (position, velocity),
// F = [1 1; 0 1], H = [1 0], Q = a^2 [1/4 1/2; 1/2 1], R = r^2, started at
// the first measurement with P = diag(r^2, v^2).
struct ScalarCv {
  double x, v, pxx, pxv, pvv;
  double r2, a2;
  ScalarCv(double z, double r, double a, double v0) : x(z), v(0), pxx(r * r), pxv(0), pvv(v0 * v0), r2(r * r), a2(a * a) {}
  void Predict() {
    x += v;
    const double nxx = pxx + 2 * pxv + pvv + 0.25 * a2;
    const double nxv = pxv + pvv + 0.5 * a2;
    const double nvv = pvv + a2;
    pxx = nxx, pxv = nxv, pvv = nvv;
  }
  double S() const { return pxx + r2; }
  void Correct(double z) {
    const double kx = pxx / S(), kv = pxv / S();
    const double e = z - x;
    x += kx * e;
    v += kv * e;
    const double nxx = (1 - kx) * pxx;
    const double nxv = (1 - kx) * pxv;
    const double nvv = pvv - kv * pxv;
    pxx = nxx, pxv = nxv, pvv = nvv;
  }
};

// Three head positions: the filter's prediction and its innovation
// covariance after each are those of the written-out filter, per coordinate.
TEST(ExtremityFilter, PredictionIsTheClosedFormConstantVelocityFilter) {
  const LabellingOptions o;
  ExtremityLabeller labeller(o);
  const std::vector<cv::Point2d> head_px = {{150, 52}, {154, 53}, {159, 55}};
  std::optional<ScalarCv> fx, fy;
  for (const cv::Point2d& p : head_px) {
    const FrameObservation obs = Label(labeller, {{p.x, p.y, 30}});
    ASSERT_TRUE(obs.visible[kHeadIndex]);
    EXPECT_EQ(obs.points_px[kHeadIndex], Vec2(p.x, p.y));  // the peak itself is reported
    const double zx = (p.x - 150) / 200, zy = (p.y - 150) / 200;
    if (!fx) {
      fx.emplace(zx, o.kalman_measurement_sigma, o.kalman_acceleration_sigma, o.kalman_initial_velocity_sigma);
      fy.emplace(zy, o.kalman_measurement_sigma, o.kalman_acceleration_sigma, o.kalman_initial_velocity_sigma);
    } else {
      fx->Correct(zx);
      fy->Correct(zy);
    }
    fx->Predict();
    fy->Predict();
    cv::Matx22d s;
    const std::optional<cv::Point2d> predicted = labeller.PredictedOffset(kHeadIndex, &s);
    ASSERT_TRUE(predicted.has_value());
    EXPECT_NEAR(predicted->x, fx->x, 1e-12);
    EXPECT_NEAR(predicted->y, fy->x, 1e-12);
    EXPECT_NEAR(s(0, 0), fx->S(), 1e-12);
    EXPECT_NEAR(s(1, 1), fy->S(), 1e-12);
    EXPECT_NEAR(s(0, 1), 0.0, 1e-15);
  }
  // The first prediction is the first point (no velocity yet), with the
  // variance r^2 + v0^2 + a^2 / 4 of the position plus r^2 of the peak.
  ExtremityLabeller fresh(o);
  Label(fresh, {{150, 52, 30}});
  cv::Matx22d s;
  const cv::Point2d p0 = *fresh.PredictedOffset(kHeadIndex, &s);
  EXPECT_NEAR(p0.x, 0.0, 1e-15);
  EXPECT_NEAR(p0.y, -0.49, 1e-15);
  const double r2 = o.kalman_measurement_sigma * o.kalman_measurement_sigma;
  const double v2 = o.kalman_initial_velocity_sigma * o.kalman_initial_velocity_sigma;
  const double a2 = o.kalman_acceleration_sigma * o.kalman_acceleration_sigma;
  EXPECT_NEAR(s(0, 0), 2 * r2 + v2 + 0.25 * a2, 1e-15);
  // A frame without a person moves the prediction on by the velocity.
  ExtremityLabeller moving(o);
  for (const cv::Point2d& p : head_px) Label(moving, {{p.x, p.y, 30}});
  const cv::Point2d before = *moving.PredictedOffset(kHeadIndex);
  ScalarCv gx = *fx;
  moving.SkipFrame();
  gx.Predict();
  EXPECT_NEAR(moving.PredictedOffset(kHeadIndex)->x, gx.x, 1e-12);
  EXPECT_GT(moving.PredictedOffset(kHeadIndex)->x, before.x);
  EXPECT_FALSE(moving.PredictedOffset(kLeftHandIndex).has_value());
  EXPECT_THROW(moving.PredictedOffset(kNumExtremities), std::invalid_argument);
}

// The head moves 2 px a frame to the right; at frame 8 the star skeleton
// gives a peak 36 px to its left instead (a hair tuft, a raised hand's
// fist): within max_jump (60 px) but far outside the filter's gate, so it is
// not taken; the head is found again on the next frame.
TEST(ExtremityFilter, ASpuriousPeakOutsideTheGateIsRejected) {
  const auto head_x = [](int f) { return 140.0 + 2.0 * f; };
  const auto run = [&](const LabellingOptions& options, FrameObservation* at_spurious) {
    ExtremityLabeller labeller(options);
    for (int f = 0; f < 12; ++f) {
      const double x = f == 8 ? head_x(f) - 36 : head_x(f);
      const FrameObservation o = Label(labeller, {{x, 52, 30}});
      if (f == 8) {
        *at_spurious = o;
      } else {
        SCOPED_TRACE("frame " + std::to_string(f));
        ASSERT_TRUE(o.visible[kHeadIndex]);
        EXPECT_EQ(o.points_px[kHeadIndex], Vec2(x, 52));
      }
    }
  };
  LabellingOptions options;
  FrameObservation o;
  run(options, &o);
  EXPECT_FALSE(o.visible[kHeadIndex]);
  EXPECT_EQ(o.confidence[kHeadIndex], 0.0);

  // Reported at the prediction instead, for one frame, at half the confidence.
  options.predicted_frames = 1;
  run(options, &o);
  ASSERT_TRUE(o.visible[kHeadIndex]);
  EXPECT_NEAR(o.points_px[kHeadIndex].x(), head_x(8), 1.0);
  EXPECT_NEAR(o.points_px[kHeadIndex].y(), 52, 0.5);
  EXPECT_DOUBLE_EQ(o.confidence[kHeadIndex], 0.5);

  // Without the gate (the old rule, max_jump alone) the spurious peak is taken.
  options.predicted_frames = 0;
  options.kalman_gate_chi2 = 1e9;
  run(options, &o);
  ASSERT_TRUE(o.visible[kHeadIndex]);
  EXPECT_EQ(o.points_px[kHeadIndex].x(), head_x(8) - 36);
}

// A hand swinging out fast (8 px = 0.04 heights a frame, then 16 px) at
// constant velocity: the filter learns the velocity and keeps every frame,
// where a gate about the last position would lose it.
TEST(ExtremityFilter, AFastTrueMotionIsKept) {
  ExtremityLabeller labeller;
  double x = 200;
  for (int f = 0; f < 14; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    x += f < 7 ? 8.0 : 16.0;
    const FrameObservation o = Label(labeller, {{150, 52, 30}, {x, 110, 30}});
    ASSERT_TRUE(o.visible[kRightHandIndex]);
    EXPECT_EQ(o.points_px[kRightHandIndex], Vec2(x, 110));
  }
  // The prediction is ahead of the last point by about the last step.
  EXPECT_NEAR(labeller.PredictedOffset(kRightHandIndex)->x * 200 + 150 - x, 16.0, 3.0);
}

// Unseen frames widen the gate: a point that comes back after a gap, moved
// further than one frame's gate, is taken again.
TEST(ExtremityFilter, TheGateWidensWhileAPointIsUnseen) {
  ExtremityLabeller labeller;
  for (int f = 0; f < 6; ++f) Label(labeller, {{150, 52, 30}, {200, 110, 30}});
  cv::Matx22d s1, s3;
  labeller.PredictedOffset(kRightHandIndex, &s1);
  Label(labeller, {{150, 52, 30}});
  Label(labeller, {{150, 52, 30}});
  labeller.PredictedOffset(kRightHandIndex, &s3);
  EXPECT_GT(s3(0, 0), 2.0 * s1(0, 0));
  const FrameObservation o = Label(labeller, {{150, 52, 30}, {220, 120, 30}});
  EXPECT_TRUE(o.visible[kRightHandIndex]);
  EXPECT_EQ(o.points_px[kRightHandIndex], Vec2(220, 120));
}

// A copy of a labeller has filters of its own: labelling on the copy leaves
// the original's predictions alone.
TEST(ExtremityFilter, ACopiedLabellerGoesOnIndependently) {
  ExtremityLabeller original;
  Label(original, {{150, 52, 30}});
  Label(original, {{152, 52, 30}});
  const cv::Point2d before = *original.PredictedOffset(kHeadIndex);
  ExtremityLabeller copy = original;
  EXPECT_EQ(*copy.PredictedOffset(kHeadIndex), before);
  Label(copy, {{160, 54, 30}});
  copy.SkipFrame();
  EXPECT_NE(*copy.PredictedOffset(kHeadIndex), before);
  EXPECT_EQ(*original.PredictedOffset(kHeadIndex), before);
  ExtremityLabeller assigned;
  assigned = original;
  Label(assigned, {{140, 50, 30}});
  EXPECT_EQ(*original.PredictedOffset(kHeadIndex), before);
}

TEST(ExtremityFilter, BadFieldsAreNamed) {
  const auto expect_bad = [](const LabellingOptions& o, const std::string& field) {
    std::string error;
    EXPECT_FALSE(o.Check(&error)) << field;
    EXPECT_EQ(error.rfind(field, 0), 0u) << error;
    EXPECT_THROW(ExtremityLabeller{o}, OptionsError);
  };
  LabellingOptions o;
  o.kalman_measurement_sigma = 0.0;
  expect_bad(o, "kalman_measurement_sigma");
  o = {};
  o.kalman_acceleration_sigma = -1.0;
  expect_bad(o, "kalman_acceleration_sigma");
  o = {};
  o.kalman_initial_velocity_sigma = std::nan("");
  expect_bad(o, "kalman_initial_velocity_sigma");
  o = {};
  o.kalman_gate_chi2 = 0.0;
  expect_bad(o, "kalman_gate_chi2");
  o = {};
  o.predicted_frames = o.max_track_gap_frames + 1;
  expect_bad(o, "predicted_frames");
  o = {};
  o.predicted_confidence_factor = 1.5;
  expect_bad(o, "predicted_confidence_factor");
}

}  // namespace
}  // namespace hgpt::vision
