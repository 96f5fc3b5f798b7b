#include "pipeline/latent_plot.h"
#include "pipeline/output_files.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/common/error.h"

namespace hgpt::pipeline {
namespace {

constexpr int kCaptionPx = 38;
constexpr int kRowLabelPx = 30;
constexpr int kMarginPx = 14;
const cv::Scalar kInk(40, 40, 40);

void PutText(cv::Mat* image, const std::string& text, cv::Point at, double scale, int thickness = 1,
             const cv::Scalar& color = kInk) {
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

void DrawPanel(cv::Mat* image, const LatentPanel& panel, cv::Rect box) {
  cv::rectangle(*image, box, cv::Scalar(200, 200, 200), 1);
  PutText(image, panel.title, {box.x + 6, box.y + 16}, 0.45, 1);
  if (!panel.subtitle.empty()) PutText(image, panel.subtitle, {box.x + 6, box.y + 33}, 0.42, 1);
  const cv::Rect plot(box.x + kMarginPx, box.y + kCaptionPx + 4, box.width - 2 * kMarginPx,
                      box.height - kCaptionPx - 4 - kMarginPx);

  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  for (const LatentSeries& s : panel.series) {
    for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
      const cv::Point2d p = ObliqueProjection(s.points.row(i).transpose());
      u0 = std::min(u0, p.x), u1 = std::max(u1, p.x);
      v0 = std::min(v0, p.y), v1 = std::max(v1, p.y);
    }
  }
  if (!std::isfinite(u0)) return;
  const double span = std::max({u1 - u0, v1 - v0, 1e-9});
  const double scale = std::min(plot.width, plot.height) / span;
  const double cu = 0.5 * (u0 + u1), cv_ = 0.5 * (v0 + v1);
  const auto to_px = [&](const Eigen::Ref<const VecX>& x) {
    const cv::Point2d p = ObliqueProjection(x);
    return cv::Point(static_cast<int>(std::lround(plot.x + 0.5 * plot.width + scale * (p.x - cu))),
                     static_cast<int>(std::lround(plot.y + 0.5 * plot.height - scale * (p.y - cv_))));
  };

  // Axis triad in the lower-left corner: the projection itself.
  const cv::Point origin(box.x + 22, box.y + box.height - 22);
  const char* names[3] = {"x1", "x2", "x3"};
  for (int k = 0; k < 3; ++k) {
    VecX e = VecX::Zero(3);
    e[k] = 1.0;
    const cv::Point2d d = ObliqueProjection(e);
    const cv::Point tip(origin.x + static_cast<int>(16 * d.x), origin.y - static_cast<int>(16 * d.y));
    cv::line(*image, origin, tip, cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
    PutText(image, names[k], tip + cv::Point(2, k == 1 ? -2 : 4), 0.3, 1, cv::Scalar(120, 120, 120));
  }

  for (const LatentSeries& s : panel.series) {
    for (Eigen::Index i = 1; i < s.points.rows(); ++i)
      cv::line(*image, to_px(s.points.row(i - 1).transpose()), to_px(s.points.row(i).transpose()), s.color,
               s.thickness, cv::LINE_AA);
    if (s.dots)
      for (Eigen::Index i = 0; i < s.points.rows(); ++i)
        cv::circle(*image, to_px(s.points.row(i).transpose()), 2 + s.thickness / 2, s.color, cv::FILLED,
                   cv::LINE_AA);
    if (s.mark_start && s.points.rows() > 0)
      cv::circle(*image, to_px(s.points.row(0).transpose()), 7, cv::Scalar(0, 160, 0), 2, cv::LINE_AA);
  }
}

}  // namespace

cv::Point2d ObliqueProjection(const Eigen::Ref<const VecX>& x) {
  const double c = 0.5 * std::sqrt(0.5);
  return {x[0] + c * x[2], x[1] + c * x[2]};
}

cv::Mat DrawLatentPanels(const std::vector<std::vector<LatentPanel>>& rows, const std::vector<std::string>& row_labels,
                         int panel_px) {
  size_t columns = 1;
  for (const auto& r : rows) columns = std::max(columns, r.size());
  const int width = static_cast<int>(columns) * panel_px;
  const int height = static_cast<int>(rows.size()) * (panel_px + kRowLabelPx);
  cv::Mat image(std::max(height, 1), width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t r = 0; r < rows.size(); ++r) {
    const int top = static_cast<int>(r) * (panel_px + kRowLabelPx);
    if (r < row_labels.size()) PutText(&image, row_labels[r], {8, top + 21}, 0.6, 2);
    for (size_t c = 0; c < rows[r].size(); ++c)
      DrawPanel(&image, rows[r][c], cv::Rect(static_cast<int>(c) * panel_px, top + kRowLabelPx, panel_px, panel_px));
  }
  return image;
}

void WritePng(const cv::Mat& image, const std::string& path) {
  MakeParentDirectories(path);
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw InputError(path, std::string("cannot write PNG: ") + e.what());
  }
  if (!ok) throw InputError(path, "cannot write PNG");
}

MotionParticles ParticlesOfMotion(const ParticleSnapshot& snapshot, int motion) {
  const size_t n = snapshot.x_all.size();
  if (!snapshot.motion.empty() && snapshot.motion.size() != n)
    throw std::invalid_argument("ParticlesOfMotion: " + std::to_string(snapshot.motion.size()) + " motion labels for " +
                                std::to_string(n) + " particles");
  if (!snapshot.weight.empty() && snapshot.weight.size() != n)
    throw std::invalid_argument("ParticlesOfMotion: " + std::to_string(snapshot.weight.size()) + " weights for " +
                                std::to_string(n) + " particles");
  MotionParticles out;
  for (size_t i = 0; i < n; ++i) {
    const int label = snapshot.motion.empty() ? 0 : snapshot.motion[i];
    const double w = snapshot.weight.empty() ? 0.0 : snapshot.weight[i];
    if (label == motion) {
      out.x_all.push_back(snapshot.x_all[i]);
      if (!snapshot.weight.empty()) out.weight.push_back(w);
    } else {
      ++out.num_other;
      out.other_weight += w;
    }
  }
  if (!out.weight.empty()) {
    const double factor = static_cast<double>(n) / static_cast<double>(out.weight.size());
    for (double& w : out.weight) w *= factor;
  }
  return out;
}

}  // namespace hgpt::pipeline
