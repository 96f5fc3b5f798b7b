#pragma once
// Panels of 3-D latent trajectories drawn with OpenCV (paper Fig. 2 and 3):
// each point is projected by one fixed oblique (cabinet) projection, each
// panel is scaled to its own points, and panels are laid out in rows.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "core/common/eigen_types.h"

namespace hgpt::pipeline {

// One trajectory of a panel: N x 3 latent points (rows), drawn as a polyline
// and optionally with a dot per point; the first point can be ringed.
struct LatentSeries {
  MatX points;
  cv::Scalar color{0, 0, 0};  // BGR
  int thickness = 1;
  bool dots = false;
  bool mark_start = false;
};

struct LatentPanel {
  std::string title;     // first caption line, e.g. "(a) full-body X_all"
  std::string subtitle;  // second caption line (may be empty)
  std::vector<LatentSeries> series;
};

// The oblique projection of a latent point to the plane (x1 right, x2 up,
// x3 receding at 45 degrees, half length).
cv::Point2d ObliqueProjection(const Eigen::Ref<const VecX>& x);

// Draws rows of panels (panel_px square each) with a label above each row on
// a white image (BGR, 8-bit). Rows may have different panel counts.
cv::Mat DrawLatentPanels(const std::vector<std::vector<LatentPanel>>& rows,
                         const std::vector<std::string>& row_labels, int panel_px = 300);

// Writes an image as PNG; throws InputError naming the path on failure.
void WritePng(const cv::Mat& image, const std::string& path);

}  // namespace hgpt::pipeline
