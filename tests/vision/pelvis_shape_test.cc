// The pelvis from the silhouette's shape (vision/labelling.h EstimatePelvis;
// docs/detector.md: Pelvis from the shape): drawn trousers whose leg split
// is known in closed form, the fallbacks and their reasons, and the bias
// over a family of stick-figure poses whose hip is known.
#include "vision/labelling.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/vision/synthetic_figure.h"

namespace hgpt::vision {
namespace {

// A person in trousers, front or back view: head, a rectangular torso down
// to the crotch, and two legs whose inner edges leave the crotch point
// (cx, crotch) at the given angles from the vertical (outwards), so the gap
// between them has its apex exactly there.
struct Trousers {
  double cx = 320, top = 40, crotch = 250, bottom = 440;
  double torso_half_width = 40;
  double left_inner_deg = 10, right_inner_deg = 10;
  double leg_width = 34;          // of each leg, horizontally, at the foot
  double arm_bottom = -1;         // > 0: arms hang beside the torso, 8 px from it, down to this row
  double knees_joined_from = -1;  // > 0: the legs touch over rows [this, this + 20] (knees together)
  bool right_leg_cut = false;     // the right leg starts 60 rows below the crotch (not attached)
};

cv::Mat Draw(const Trousers& t, cv::Rect* box) {
  cv::Mat m = cv::Mat::zeros(480, 640, CV_8UC1);
  const auto P = [](double x, double y) { return cv::Point(cvRound(x), cvRound(y)); };
  cv::circle(m, P(t.cx, t.top + 25), 25, cv::Scalar(255), cv::FILLED);
  cv::rectangle(m, P(t.cx - 12, t.top + 40), P(t.cx + 12, t.top + 60), cv::Scalar(255), cv::FILLED);
  cv::rectangle(m, P(t.cx - t.torso_half_width, t.top + 55), P(t.cx + t.torso_half_width, t.crotch), cv::Scalar(255),
                cv::FILLED);
  const double legs = t.bottom - t.crotch;
  const auto leg = [&](double sign, double inner_deg, double start) {
    const double s = legs * std::tan(inner_deg * CV_PI / 180.0);
    const double outer_top = t.torso_half_width, inner_top = (start - t.crotch) * std::tan(inner_deg * CV_PI / 180.0);
    const std::vector<cv::Point> poly = {P(t.cx + sign * inner_top, start), P(t.cx + sign * outer_top, start),
                                         P(t.cx + sign * (s + t.leg_width), t.bottom), P(t.cx + sign * s, t.bottom)};
    cv::fillConvexPoly(m, poly, cv::Scalar(255));
  };
  leg(-1, t.left_inner_deg, t.crotch);
  leg(+1, t.right_inner_deg, t.right_leg_cut ? t.crotch + 60 : t.crotch);
  if (t.arm_bottom > 0) {
    for (double sign : {-1.0, 1.0}) {
      const double inner = t.cx + sign * (t.torso_half_width + 8), outer = inner + sign * 18;
      cv::rectangle(m, P(std::min(inner, outer), t.top + 58), P(std::max(inner, outer), t.arm_bottom),
                    cv::Scalar(255), cv::FILLED);
      // The shoulder joins the arm to the torso.
      cv::rectangle(m, P(t.cx - t.torso_half_width - 26, t.top + 55), P(t.cx + t.torso_half_width + 26, t.top + 75),
                    cv::Scalar(255), cv::FILLED);
    }
  }
  if (t.knees_joined_from > 0)
    cv::rectangle(m, P(t.cx - 60, t.knees_joined_from), P(t.cx + 60, t.knees_joined_from + 20), cv::Scalar(255),
                  cv::FILLED);
  *box = cv::boundingRect(m);
  return m;
}

// The options with the shape on (it is off by default).
LabellingOptions ShapeOptions() {
  LabellingOptions o;
  o.pelvis_from_shape = true;
  return o;
}

PelvisEstimate Estimate(const Trousers& t, const LabellingOptions& options = ShapeOptions(), bool with_head = true) {
  cv::Rect box;
  const cv::Mat m = Draw(t, &box);
  return EstimatePelvis(m, box, cv::Point2d(t.cx, 0.5 * (t.top + t.bottom)),
                        with_head ? std::optional<double>(t.top) : std::nullopt, options);
}

// The gap is at least 1 px wide once its edges are 1 px apart, so its first
// row is at most 1 / (tan a + tan b) rows below the apex, plus a row of
// rasterisation on each edge.
double SplitBound(const Trousers& t) {
  return 2.0 + 1.0 / (std::tan(t.left_inner_deg * CV_PI / 180.0) + std::tan(t.right_inner_deg * CV_PI / 180.0));
}

TEST(PelvisShape, TheLegSplitIsTheCrotchAndThePelvisIsAnchoredOnIt) {
  const LabellingOptions options = ShapeOptions();
  std::vector<Trousers> shapes;
  for (double crotch : {230.0, 250.0, 270.0}) {
    for (double deg : {6.0, 10.0, 20.0}) {
      Trousers t;
      t.crotch = crotch;
      t.left_inner_deg = deg;
      t.right_inner_deg = deg;
      shapes.push_back(t);
    }
  }
  Trousers stride;  // side view: one leg forward, one back, at different angles
  stride.left_inner_deg = 25;
  stride.right_inner_deg = 5;
  shapes.push_back(stride);
  Trousers arms = shapes[4];  // hands beside the hips, ending below the crotch
  arms.arm_bottom = 300;
  shapes.push_back(arms);
  for (const Trousers& t : shapes) {
    SCOPED_TRACE("crotch " + std::to_string(t.crotch) + ", legs at " + std::to_string(t.left_inner_deg) + " and " +
                 std::to_string(t.right_inner_deg) + " deg" + (t.arm_bottom > 0 ? ", arms down" : ""));
    const PelvisEstimate e = Estimate(t, options);
    ASSERT_EQ(e.source, PelvisSource::kLegSplit) << e.fallback_reason;
    EXPECT_EQ(PelvisSourceName(e.source), std::string("leg_split"));
    EXPECT_TRUE(e.fallback_reason.empty());
    EXPECT_EQ(e.top_px, t.top);
    EXPECT_EQ(e.bottom_px, t.bottom);
    // The split is the crotch, within the gap's opening rows; its column the
    // middle of the gap there.
    EXPECT_GE(e.split_y_px, t.crotch - 0.5);
    EXPECT_LE(e.split_y_px, t.crotch + SplitBound(t));
    EXPECT_NEAR(e.split_x_px, t.cx, 1.0 + 0.5 * SplitBound(t) * std::tan(t.left_inner_deg * CV_PI / 180));
    // The pelvis: pelvis_split_fraction of the way from the head top down to
    // the split, in the middle of the torso's run.
    EXPECT_DOUBLE_EQ(e.point_px.y, t.top + options.pelvis_split_fraction * (e.split_y_px - t.top));
    EXPECT_NEAR(e.point_px.x, t.cx, 0.5 + 1e-9);
    // The gap was followed from the feet (the lowest row with two legs) up.
    EXPECT_GT(e.gap_rows, 0.8 * (t.bottom - t.crotch - SplitBound(t)));
    EXPECT_DOUBLE_EQ(e.confidence, 0.5);
  }
  // Without the head top the blob top anchors it, with less confidence.
  const PelvisEstimate e = Estimate(shapes[4], options, /*with_head=*/false);
  EXPECT_EQ(e.source, PelvisSource::kLegSplit);
  EXPECT_EQ(e.top_px, 40 + 0.0);  // the head circle's top row is the blob's
  EXPECT_DOUBLE_EQ(e.confidence, 0.25);
}

TEST(PelvisShape, WithoutAUsableSplitTheFixedFractionIsUsedAndSaysWhy) {
  LabellingOptions options = ShapeOptions();
  const auto expect_fallback = [&](const Trousers& t, const std::string& reason_start, bool with_head = true) {
    const PelvisEstimate e = Estimate(t, options, with_head);
    EXPECT_EQ(e.source, PelvisSource::kHeightFraction);
    EXPECT_EQ(PelvisSourceName(e.source), std::string("height_fraction"));
    EXPECT_EQ(e.fallback_reason.rfind(reason_start, 0), 0u) << e.fallback_reason;
    // pelvis_height_fraction of the way from the top anchor to the blob
    // bottom, in the middle of the torso's run on that row.
    EXPECT_EQ(e.point_px.y, std::lround(e.top_px + options.pelvis_height_fraction * (t.bottom - e.top_px)));
    EXPECT_NEAR(e.point_px.x, t.cx, 0.5 + 1e-9);
    EXPECT_DOUBLE_EQ(e.confidence, with_head ? 1.0 : 0.5);
    return e;
  };
  Trousers together;  // legs together: no gap at all
  together.left_inner_deg = 0;
  together.right_inner_deg = 0;
  expect_fallback(together, "no gap between the legs");
  expect_fallback(together, "no gap between the legs", /*with_head=*/false);
  Trousers knees;  // knees together: the gap from the feet ends at the knees, 0.78 of the height down
  knees.knees_joined_from = 330;
  const PelvisEstimate k = expect_fallback(knees, "the legs split at 0.7");
  EXPECT_NEAR(k.split_y_px, 350.5, 1.0);  // found, but outside the band
  Trousers arms = together;  // legs together, hands beside the thighs down into the leg zone
  arms.arm_bottom = 400;
  expect_fallback(arms, "the legs split at 0.1");  // followed up to the shoulder: no crotch
  Trousers cut;  // the right leg is not attached: the gap opens to the outside
  cut.right_leg_cut = true;
  expect_fallback(cut, "the gap between the legs opens to the outside");
  // Off (the default): the fixed fraction even where the legs split.
  EXPECT_FALSE(LabellingOptions{}.pelvis_from_shape);
  options.pelvis_from_shape = false;
  expect_fallback(Trousers{}, "pelvis_from_shape is off");
}

TEST(PelvisShape, BadInputThrows) {
  const LabellingOptions options;
  EXPECT_THROW(EstimatePelvis(cv::Mat(), cv::Rect(0, 0, 1, 1), {0, 0}, std::nullopt, options), std::invalid_argument);
  EXPECT_THROW(EstimatePelvis(cv::Mat::zeros(10, 10, CV_32F), cv::Rect(0, 0, 1, 1), {0, 0}, std::nullopt, options),
               std::invalid_argument);
  EXPECT_THROW(EstimatePelvis(cv::Mat::zeros(10, 10, CV_8UC1), cv::Rect(20, 20, 5, 5), {0, 0}, std::nullopt, options),
               std::invalid_argument);
}

TEST(PelvisShape, BadFieldsAreNamed) {
  const auto expect_bad = [](const LabellingOptions& o, const std::string& field) {
    std::string error;
    EXPECT_FALSE(o.Check(&error)) << field;
    EXPECT_EQ(error.rfind(field, 0), 0u) << error;
  };
  LabellingOptions o;
  o.pelvis_split_fraction = 1.0;
  expect_bad(o, "pelvis_split_fraction");
  o = {};
  o.pelvis_leg_zone = 0.0;
  expect_bad(o, "pelvis_leg_zone");
  o = {};
  o.pelvis_split_min = std::nan("");
  expect_bad(o, "pelvis_split_min");
  o = {};
  o.pelvis_split_max = o.pelvis_split_min;
  expect_bad(o, "pelvis_split_max");
}

}  // namespace
}  // namespace hgpt::vision
