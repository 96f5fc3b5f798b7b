#include "vision/overlay.h"

#include <opencv2/imgproc.hpp>

#include <array>
#include <stdexcept>
#include <string>

#include "core/mocap/extremities.h"

namespace hgpt::vision {

void DrawDetection(cv::Mat& image, const Detection& detection) {
  if (image.empty() || image.type() != CV_8UC3)
    throw std::invalid_argument("DrawDetection: expected a non-empty CV_8UC3 image");
  const DetectorReport& report = detection.report;
  const FrameObservation& obs = detection.observation;
  // The product's one palette (core/tracking/observation.h).
  auto color = [](int j) {
    const std::array<int, 3>& c = kTrackedPointColorsBgr[static_cast<size_t>(j)];
    return cv::Scalar(c[0], c[1], c[2]);
  };
  if (!report.contour.empty()) {
    cv::polylines(image, std::vector<std::vector<cv::Point>>{report.contour}, true, cv::Scalar(255, 255, 0), 2,
                  cv::LINE_AA);
    cv::drawMarker(image, cv::Point(cvRound(report.centroid_px.x), cvRound(report.centroid_px.y)),
                   cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 12, 1);
  }
  for (const StarPeak& p : report.peaks) {
    cv::circle(image, cv::Point(cvRound(p.point_px.x), cvRound(p.point_px.y)), 3, cv::Scalar(160, 160, 160),
               cv::FILLED, cv::LINE_AA);
  }
  const int radius = std::max(4, image.rows / 90);
  const double font_scale = std::max(0.4, image.rows / 900.0);
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    if (!obs.visible[j]) continue;
    const cv::Point p(cvRound(obs.points_px[j].x()), cvRound(obs.points_px[j].y()));
    cv::circle(image, p, radius, color(j), cv::FILLED, cv::LINE_AA);
    cv::circle(image, p, radius, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(image, kExtremityNames[j], p + cv::Point(radius + 2, -radius), cv::FONT_HERSHEY_SIMPLEX, font_scale,
                color(j), 1, cv::LINE_AA);
  }
  const std::string status = "frame " + std::to_string(obs.frame_index) + "  " +
                             DetectionStatusName(report.status) + "  blobs " + std::to_string(report.num_blobs);
  // Bottom left: the top edge carries the panel titles of the side-by-side overlay.
  cv::putText(image, status, cv::Point(8, image.rows - 8), cv::FONT_HERSHEY_SIMPLEX, font_scale,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace hgpt::vision
