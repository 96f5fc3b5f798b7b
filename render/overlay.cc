#include "render/overlay.h"
#include "core/common/check_option.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/common/error.h"
#include "core/mocap/extremities.h"
#include "core/tracking/observation.h"

namespace hgpt {
namespace {

void RequireBgr(const cv::Mat* image, const char* what) {
  if (!image || image->empty() || image->type() != CV_8UC3)
    throw std::invalid_argument(std::string(what) + " needs a non-empty CV_8UC3 image");
}

// Sub-pixel drawing: OpenCV takes fixed-point coordinates with `shift` bits.
constexpr int kShift = 4;
cv::Point FixedPoint(const Vec2& px) {
  // OpenCV's pixel centres are integers, as in camera.h.
  return cv::Point(static_cast<int>(std::lround(px.x() * (1 << kShift))),
                   static_cast<int>(std::lround(px.y() * (1 << kShift))));
}

cv::Scalar ToBgr(const ColorRgb& c) { return cv::Scalar(255.0 * c.b, 255.0 * c.g, 255.0 * c.r); }

void DrawTextWithShadow(cv::Mat* image, const std::string& text, cv::Point origin, double scale,
                        const cv::Scalar& color) {
  cv::putText(*image, text, origin + cv::Point(1, 1), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 2,
              cv::LINE_AA);
  cv::putText(*image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

}  // namespace

const char* TrackedPointName(int i) { return kExtremityNames.at(i); }

cv::Scalar TrackedPointColor(int i) {
  const std::array<int, 3>& c = kTrackedPointColorsBgr.at(static_cast<size_t>(i));
  return cv::Scalar(c[0], c[1], c[2]);
}

bool PointOverlayOptions::Check(std::string* error) const {
  const OptionFailure fail(error, "PointOverlayOptions: ");
  if (radius_px <= 0) return fail("radius_px must be > 0 (got " + std::to_string(radius_px) + ")");
  if (thickness_px <= 0) return fail("thickness_px must be > 0 (got " + std::to_string(thickness_px) + ")");
  if (!(font_scale > 0.0)) return fail("font_scale must be > 0 (got " + std::to_string(font_scale) + ")");
  return true;
}

void DrawTrackedPoints(const TrackedPoints2D& points, cv::Mat* image, const PointOverlayOptions& options) {
  ThrowIfInvalid(options);
  RequireBgr(image, "DrawTrackedPoints");
  for (int i = 0; i < kNumTrackedPoints; ++i) {
    const TrackedPoint2D& p = points[i];
    if (!p.px.allFinite()) continue;
    if (!p.visible && !options.draw_invisible) continue;
    const double confidence = std::clamp(p.confidence, 0.0, 1.0);
    const cv::Point centre = FixedPoint(p.px);
    const cv::Scalar color = p.visible ? TrackedPointColor(i) : cv::Scalar(160, 160, 160);
    // Radius shrinks with confidence but stays visible at 0.
    const int radius = std::max(2, static_cast<int>(std::lround(options.radius_px * (0.4 + 0.6 * confidence))));
    if (p.visible) {
      cv::circle(*image, centre, radius << kShift, color, cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(*image, centre, radius << kShift, cv::Scalar(0, 0, 0), 1, cv::LINE_AA, kShift);
    } else {
      cv::circle(*image, centre, radius << kShift, color, options.thickness_px, cv::LINE_AA, kShift);
    }
    if (options.draw_labels) {
      std::string text = kExtremityNames[i];
      if (options.draw_confidence) {
        char buffer[16];
        std::snprintf(buffer, sizeof(buffer), " %.2f", confidence);
        text += buffer;
      }
      const cv::Point origin(static_cast<int>(std::lround(p.px.x())) + radius + 3,
                             static_cast<int>(std::lround(p.px.y())) - radius);
      DrawTextWithShadow(image, text, origin, options.font_scale, color);
    }
  }
}

bool SkeletonOverlayOptions::Check(std::string* error) const {
  const OptionFailure fail(error, "SkeletonOverlayOptions: ");
  if (line_thickness_px <= 0)
    return fail("line_thickness_px must be > 0 (got " + std::to_string(line_thickness_px) + ")");
  if (joint_radius_px < 0) return fail("joint_radius_px must be >= 0 (got " + std::to_string(joint_radius_px) + ")");
  return true;
}

void DrawReprojectedSkeleton(const BodyDrawList& body, const Camera& camera, cv::Mat* image,
                             const SkeletonOverlayOptions& options) {
  ThrowIfInvalid(options);
  ThrowIfInvalid(camera);
  RequireBgr(image, "DrawReprojectedSkeleton");
  const double near = camera.near_m;
  for (const Capsule& c : body.capsules) {
    // Clip the segment to the part in front of the near plane.
    Vec3 a = c.a_m;
    Vec3 b = c.b_m;
    const double da = camera.Depth(a);
    const double db = camera.Depth(b);
    if (da < near && db < near) continue;
    if (da < near) a = a + (b - a) * ((near - da) / (db - da));
    if (db < near) b = b + (a - b) * ((near - db) / (da - db));
    const cv::Scalar color = options.use_body_colors ? ToBgr(c.color) : options.line_color;
    const cv::Point pa = FixedPoint(camera.Project(a));
    const cv::Point pb = FixedPoint(camera.Project(b));
    cv::line(*image, pa, pb, color, options.line_thickness_px, cv::LINE_AA, kShift);
    if (options.joint_radius_px > 0) {
      if (da >= near) cv::circle(*image, pa, options.joint_radius_px << kShift, color, cv::FILLED, cv::LINE_AA, kShift);
      if (db >= near) cv::circle(*image, pb, options.joint_radius_px << kShift, color, cv::FILLED, cv::LINE_AA, kShift);
    }
  }
}

bool SideBySideOptions::Check(std::string* error) const {
  if (gap_px < 0) {
    if (error) *error = "SideBySideOptions: gap_px must be >= 0 (got " + std::to_string(gap_px) + ")";
    return false;
  }
  return true;
}

cv::Mat ComposeSideBySide(const cv::Mat& left, const cv::Mat& right, const SideBySideOptions& options) {
  ThrowIfInvalid(options);
  if (left.empty() || right.empty() || left.type() != CV_8UC3 || right.type() != CV_8UC3)
    throw std::invalid_argument("ComposeSideBySide needs two non-empty CV_8UC3 images");
  const int height = left.rows;
  const int right_width = std::max(1, static_cast<int>(std::lround(double(right.cols) * height / right.rows)));
  cv::Mat scaled;
  if (right.rows == height)
    scaled = right;
  else
    cv::resize(right, scaled, cv::Size(right_width, height), 0, 0, cv::INTER_AREA);
  cv::Mat out(height, left.cols + options.gap_px + scaled.cols, CV_8UC3, options.gap_color);
  left.copyTo(out(cv::Rect(0, 0, left.cols, height)));
  scaled.copyTo(out(cv::Rect(left.cols + options.gap_px, 0, scaled.cols, height)));
  if (!options.left_title.empty())
    DrawTextWithShadow(&out, options.left_title, cv::Point(8, 20), 0.55, cv::Scalar(255, 255, 255));
  if (!options.right_title.empty())
    DrawTextWithShadow(&out, options.right_title, cv::Point(left.cols + options.gap_px + 8, 20), 0.55,
                       cv::Scalar(255, 255, 255));
  return out;
}

}  // namespace hgpt
