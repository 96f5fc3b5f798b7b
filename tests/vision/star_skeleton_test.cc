// The star skeleton alone (vision/star_skeleton.h), on contours whose peaks
// are known: stars drawn as polygons with arms of chosen lengths.
#include "vision/star_skeleton.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace hgpt::vision {
namespace {

const cv::Point2d kCenter(300, 300);

// A star of arms.size() arms around kCenter: arm k points at angle
// 2 pi k / n - pi / 2 (the first one up) and reaches arms[k] px; the notches
// between arms are `inner` px from the centre.
std::vector<cv::Point> Star(const std::vector<double>& arms, double inner, std::vector<cv::Point2d>* tips = nullptr) {
  std::vector<cv::Point> contour;
  const int n = static_cast<int>(arms.size());
  for (int k = 0; k < n; ++k) {
    for (int half = 0; half < 2; ++half) {
      const double a = (2 * k + half) * CV_PI / n - CV_PI / 2;
      const double r = half == 0 ? arms[k] : inner;
      const cv::Point p(cvRound(kCenter.x + r * std::cos(a)), cvRound(kCenter.y + r * std::sin(a)));
      contour.push_back(p);
      if (half == 0 && tips != nullptr) tips->push_back(p);
    }
  }
  return contour;
}

// The outer contour of the filled polygon, every pixel (what findContours
// gives the detector).
std::vector<cv::Point> Traced(const std::vector<cv::Point>& polygon) {
  cv::Mat mask = cv::Mat::zeros(600, 600, CV_8UC1);
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  EXPECT_EQ(contours.size(), 1u);
  return contours.empty() ? std::vector<cv::Point>{} : contours.front();
}

double Distance(const cv::Point2d& a, const cv::Point2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Index of the tip nearest `p`, and its distance in *distance.
int NearestTip(const std::vector<cv::Point2d>& tips, const cv::Point2d& p, double* distance) {
  int best = -1;
  *distance = 1e18;
  for (int k = 0; k < static_cast<int>(tips.size()); ++k) {
    if (Distance(tips[k], p) < *distance) {
      *distance = Distance(tips[k], p);
      best = k;
    }
  }
  return best;
}

TEST(StarSkeleton, PeaksOfACircleAndAStar) {
  // A circle has no prominent maximum; a five-pointed star has five.
  std::vector<cv::Point> circle, star;
  for (int i = 0; i < 360; ++i) {
    const double a = i * CV_PI / 180.0;
    circle.emplace_back(cvRound(200 + 100 * std::cos(a)), cvRound(200 + 100 * std::sin(a)));
  }
  for (int i = 0; i < 10; ++i) {
    const double a = i * CV_PI / 5.0 - CV_PI / 2;
    const double r = i % 2 == 0 ? 150 : 60;
    star.emplace_back(cvRound(200 + r * std::cos(a)), cvRound(200 + r * std::sin(a)));
  }
  EXPECT_TRUE(StarSkeletonPeaks(circle, {200, 200}, 256, 7, 10.0).empty());
  const auto peaks = StarSkeletonPeaks(star, {200, 200}, 256, 7, 10.0);
  ASSERT_EQ(peaks.size(), 5u);
  for (const StarPeak& p : peaks) {
    EXPECT_NEAR(p.distance_px, 150.0, 3.0);
    EXPECT_GT(p.prominence_px, 60.0);
  }
  EXPECT_TRUE(StarSkeletonPeaks({}, {0, 0}, 256, 7, 1.0).empty());
  EXPECT_TRUE(StarSkeletonPeaks({{1, 1}, {1, 1}, {1, 1}}, {1, 1}, 256, 7, 1.0).empty());
}

// Arms of different lengths: one peak per arm, on its tip, in contour order.
// Bound: half a resampling step (perimeter ~1500 px / 256 samples / 2 ~ 3 px)
// plus rounding of the drawn vertices.
TEST(StarSkeletonPeaks, TipsOfAStarAreFoundWhereDrawnInContourOrder) {
  const std::vector<double> arms = {150, 130, 170, 140, 120};
  std::vector<cv::Point2d> tips;
  const std::vector<cv::Point> star = Star(arms, 50, &tips);
  const std::vector<StarPeak> peaks = StarSkeletonPeaks(star, kCenter, 256, 7, 10.0);
  ASSERT_EQ(peaks.size(), arms.size());
  std::vector<int> found;
  for (size_t i = 0; i < peaks.size(); ++i) {
    const StarPeak& p = peaks[i];
    double d = 0.0;
    const int k = NearestTip(tips, p.point_px, &d);
    SCOPED_TRACE("arm " + std::to_string(k));
    EXPECT_LT(d, 4.0);
    EXPECT_NEAR(p.distance_px, arms[k], 4.0);
    EXPECT_NEAR(p.distance_px, Distance(p.point_px, kCenter), 1e-9);
    // The smoothed rise above the notches: most of arm - inner.
    EXPECT_GT(p.prominence_px, 0.6 * (arms[k] - 50));
    EXPECT_LT(p.prominence_px, arms[k] - 50 + 1.0);
    if (i > 0) {
      EXPECT_GT(p.sample, peaks[i - 1].sample);
    }
    EXPECT_GE(p.sample, 0);
    EXPECT_LT(p.sample, 256);
    found.push_back(k);
  }
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, (std::vector<int>{0, 1, 2, 3, 4}));
}

// A short arm (12 px above the notches) is a candidate only when the
// prominence threshold is below its rise.
TEST(StarSkeletonPeaks, ProminenceThresholdDropsSmallBumps) {
  std::vector<cv::Point2d> tips;
  const std::vector<cv::Point> star = Star({150, 150, 62, 150, 150}, 50, &tips);
  const std::vector<StarPeak> strict = StarSkeletonPeaks(star, kCenter, 256, 7, 20.0);
  ASSERT_EQ(strict.size(), 4u);
  for (const StarPeak& p : strict) {
    double d = 0.0;
    EXPECT_NE(NearestTip(tips, p.point_px, &d), 2);
  }
  const std::vector<StarPeak> lenient = StarSkeletonPeaks(star, kCenter, 256, 7, 3.0);
  ASSERT_EQ(lenient.size(), 5u);
  int short_arm = 0;
  for (const StarPeak& p : lenient) {
    double d = 0.0;
    if (NearestTip(tips, p.point_px, &d) == 2) {
      ++short_arm;
      EXPECT_LT(p.prominence_px, 12.5);
      EXPECT_GT(p.prominence_px, 3.0);
    }
  }
  EXPECT_EQ(short_arm, 1);
}

// The detector's input is a pixel-by-pixel contour starting anywhere: the
// same tips come out of the traced outline, whatever its starting point.
TEST(StarSkeletonPeaks, TracedContourFromAnyStartGivesTheSameTips) {
  const std::vector<double> arms = {150, 130, 170, 140, 120, 160};
  std::vector<cv::Point2d> tips;
  const std::vector<cv::Point> traced = Traced(Star(arms, 60, &tips));
  ASSERT_GT(traced.size(), 500u);
  for (const size_t shift : {size_t{0}, traced.size() / 3, traced.size() - 7}) {
    SCOPED_TRACE("start " + std::to_string(shift));
    std::vector<cv::Point> rotated(traced.begin() + static_cast<std::ptrdiff_t>(shift), traced.end());
    rotated.insert(rotated.end(), traced.begin(), traced.begin() + static_cast<std::ptrdiff_t>(shift));
    const std::vector<StarPeak> peaks = StarSkeletonPeaks(rotated, kCenter, 256, 7, 10.0);
    ASSERT_EQ(peaks.size(), arms.size());
    std::vector<int> found;
    for (const StarPeak& p : peaks) {
      double d = 0.0;
      found.push_back(NearestTip(tips, p.point_px, &d));
      EXPECT_LT(d, 5.0);
    }
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  }
}

// The options form is the explicit form with the prominence in blob heights.
TEST(StarSkeletonPeaks, OptionsFormScalesTheProminenceByTheBlobHeight) {
  const std::vector<cv::Point> star = Traced(Star({150, 150, 62, 150, 150}, 50));
  StarSkeletonOptions options;
  options.contour_samples = 200;
  options.smoothing_window = 5;
  for (const double height : {100.0, 300.0, 1000.0}) {
    options.min_peak_prominence = 0.03;
    const std::vector<StarPeak> a = StarSkeletonPeaks(star, kCenter, height, options);
    const std::vector<StarPeak> b = StarSkeletonPeaks(star, kCenter, 200, 5, 0.03 * height);
    ASSERT_EQ(a.size(), b.size()) << height;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].point_px, b[i].point_px);
      EXPECT_EQ(a[i].distance_px, b[i].distance_px);
      EXPECT_EQ(a[i].prominence_px, b[i].prominence_px);
      EXPECT_EQ(a[i].sample, b[i].sample);
    }
  }
  // 0.03 of 1000 px is above the short arm's rise, 0.03 of 100 px below.
  EXPECT_EQ(StarSkeletonPeaks(star, kCenter, 100.0, options).size(), 5u);
  EXPECT_EQ(StarSkeletonPeaks(star, kCenter, 1000.0, options).size(), 4u);
}

TEST(StarSkeletonOptions, BadFieldsAreNamed) {
  EXPECT_TRUE(StarSkeletonOptions{}.Check(nullptr));
  const auto expect_bad = [](const StarSkeletonOptions& o, const std::string& field) {
    std::string error;
    EXPECT_FALSE(o.Check(&error)) << field;
    EXPECT_EQ(error.rfind(field, 0), 0u) << error;
    EXPECT_FALSE(o.Check(nullptr));
  };
  StarSkeletonOptions o;
  o.contour_samples = 31;
  expect_bad(o, "contour_samples");
  o = {};
  o.smoothing_window = 6;
  expect_bad(o, "smoothing_window");
  o = {};
  o.smoothing_window = 33;  // > 256 / 8
  expect_bad(o, "smoothing_window");
  o = {};
  o.min_peak_prominence = 1.0;
  expect_bad(o, "min_peak_prominence");
  o = {};
  o.min_peak_prominence = std::nan("");
  expect_bad(o, "min_peak_prominence");
}

}  // namespace
}  // namespace hgpt::vision
