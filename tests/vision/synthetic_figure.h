#pragma once
// Stick figures with thick limbs drawn with OpenCV, for detector tests: an
// ellipse torso, a circle head, thick round-capped lines for arms and legs.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/silhouette_detector.h"

#include <cmath>

namespace hgpt::vision::testing {

// Limb angles are image angles from straight down, positive towards image
// right: direction (sin a, cos a). "left" is the image-left shoulder or hip.
struct StickPose {
  cv::Point2d hip{320, 250};  // the drawn hip (pelvis) point
  double height = 360;        // head top to the bottom of straight legs
  double left_arm_deg = -25, right_arm_deg = 25;
  double left_leg_deg = -6, right_leg_deg = 6;
  double shoulder_half_width = 0.09;  // fraction of height; 0 for a side view
};

// The drawn ends: the far edge of each round cap, the head top and the hip.
struct StickTips {
  cv::Point2d head, left_hand, right_hand, left_foot, right_foot, hip;
};

// Detector options for this figure: its hip is drawn 0.47 of the height
// below the head top (the product's default, 0.42, is measured on rendered
// CMU bodies, whose proportions differ from this stick figure's).
inline DetectorOptions StickFigureOptions() {
  DetectorOptions o;
  o.pelvis_height_fraction = 0.47;
  return o;
}

inline cv::Point2d Dir(double deg) {
  const double a = deg * CV_PI / 180.0;
  return {std::sin(a), std::cos(a)};
}

// Draws the figure in `color` and returns its drawn ends.
inline StickTips DrawStickFigure(cv::Mat& image, const StickPose& pose, const cv::Scalar& color) {
  const double h = pose.height;
  const cv::Point2d hip = pose.hip;
  const double top = hip.y - 0.47 * h;
  const auto pt = [](const cv::Point2d& p) { return cv::Point(cvRound(p.x), cvRound(p.y)); };
  StickTips tips;
  tips.hip = hip;
  tips.head = {hip.x, top};
  // Head and neck.
  cv::circle(image, pt({hip.x, top + 0.065 * h}), cvRound(0.065 * h), color, cv::FILLED);
  cv::line(image, pt({hip.x, top + 0.1 * h}), pt({hip.x, top + 0.18 * h}), color, cvRound(0.06 * h));
  // Torso.
  cv::ellipse(image, pt({hip.x, top + 0.32 * h}), cv::Size(cvRound(0.1 * h), cvRound(0.17 * h)), 0, 0, 360, color,
              cv::FILLED);
  // Arms from the shoulders.
  const double arm_length = 0.36 * h, arm_thickness = 0.05 * h;
  const auto arm = [&](double x_sign, double deg) {
    const cv::Point2d shoulder(hip.x + x_sign * pose.shoulder_half_width * h, top + 0.19 * h);
    const cv::Point2d end = shoulder + arm_length * Dir(deg);
    cv::line(image, pt(shoulder), pt(end), color, cvRound(arm_thickness));
    return end + 0.5 * arm_thickness * Dir(deg);
  };
  tips.left_hand = arm(-1, pose.left_arm_deg);
  tips.right_hand = arm(+1, pose.right_arm_deg);
  // Legs from the hip joints; straight legs end at top + height.
  const double leg_thickness = 0.07 * h, leg_length = 0.53 * h - 0.5 * leg_thickness;
  const auto leg = [&](double x_sign, double deg) {
    const cv::Point2d joint(hip.x + x_sign * 0.05 * h, hip.y);
    const cv::Point2d end = joint + leg_length * Dir(deg);
    cv::line(image, pt(joint), pt(end), color, cvRound(leg_thickness));
    return end + 0.5 * leg_thickness * Dir(deg);
  };
  tips.left_foot = leg(-1, pose.left_leg_deg);
  tips.right_foot = leg(+1, pose.right_leg_deg);
  return tips;
}

// A CV_8UC1 mask (255 = figure) of one figure.
inline cv::Mat StickMask(const StickPose& pose, cv::Size size, StickTips* tips) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  const StickTips t = DrawStickFigure(mask, pose, cv::Scalar(255));
  if (tips != nullptr) *tips = t;
  return mask;
}

inline double Distance(const cv::Point2d& a, const cv::Point2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace hgpt::vision::testing
