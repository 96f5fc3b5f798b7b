#include "vision/star_skeleton.h"

#include <algorithm>
#include <cmath>

#include "core/common/check_option.h"

namespace hgpt::vision {
namespace {

// Contour points equally spaced along the closed polygon.
std::vector<cv::Point2d> Resample(const std::vector<cv::Point>& contour, int num_samples) {
  const size_t n = contour.size();
  std::vector<double> cumulative(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const cv::Point d = contour[(i + 1) % n] - contour[i];
    cumulative[i + 1] = cumulative[i] + std::hypot(d.x, d.y);
  }
  const double total = cumulative[n];
  std::vector<cv::Point2d> out;
  if (!(total > 0.0)) return out;
  out.reserve(static_cast<size_t>(num_samples));
  size_t seg = 0;
  for (int k = 0; k < num_samples; ++k) {
    const double s = total * k / num_samples;
    while (seg + 1 < n && cumulative[seg + 1] < s) ++seg;
    const double len = cumulative[seg + 1] - cumulative[seg];
    const double t = len > 0.0 ? (s - cumulative[seg]) / len : 0.0;
    const cv::Point2d a(contour[seg]);
    const cv::Point2d b(contour[(seg + 1) % n]);
    out.push_back(a + t * (b - a));
  }
  return out;
}

double Norm(const cv::Point2d& p) { return std::hypot(p.x, p.y); }

}  // namespace

bool StarSkeletonOptions::Check(std::string* error) const {
  if (contour_samples < 32) return FailField(error, "contour_samples", ">= 32", contour_samples);
  if (smoothing_window < 1 || smoothing_window % 2 == 0 || smoothing_window > contour_samples / 8)
    return FailField(error, "smoothing_window", "odd, >= 1 and <= contour_samples / 8", smoothing_window);
  if (!(std::isfinite(min_peak_prominence) && min_peak_prominence > 0.0 && min_peak_prominence < 1.0))
    return FailField(error, "min_peak_prominence", "in (0, 1)", min_peak_prominence);
  return true;
}

std::vector<StarPeak> StarSkeletonPeaks(const std::vector<cv::Point>& contour, const cv::Point2d& center,
                                        int num_samples, int smoothing_window, double min_prominence_px) {
  std::vector<StarPeak> peaks;
  if (contour.size() < 3 || num_samples < 3 || smoothing_window < 1) return peaks;
  const std::vector<cv::Point2d> samples = Resample(contour, num_samples);
  if (samples.empty()) return peaks;
  const int n = static_cast<int>(samples.size());
  const auto at = [n](int i) { return ((i % n) + n) % n; };

  std::vector<double> raw(n);
  for (int i = 0; i < n; ++i) raw[i] = Norm(samples[i] - center);
  const int half = std::min(smoothing_window / 2, (n - 1) / 2);
  std::vector<double> smooth(n);
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int k = -half; k <= half; ++k) sum += raw[at(i + k)];
    smooth[i] = sum / (2 * half + 1);
  }
  const double global_min = *std::min_element(smooth.begin(), smooth.end());

  for (int i = 0; i < n; ++i) {
    const double v = smooth[i];
    if (!(v > smooth[at(i - 1)] && v >= smooth[at(i + 1)])) continue;
    // Topographic prominence on the circular signal: the lowest point on each
    // side before a higher sample; the key col is the higher of the two.
    double left_min = v, right_min = v;
    bool left_higher = false, right_higher = false;
    for (int k = 1; k < n; ++k) {
      const double s = smooth[at(i - k)];
      if (s > v) { left_higher = true; break; }
      left_min = std::min(left_min, s);
    }
    for (int k = 1; k < n; ++k) {
      const double s = smooth[at(i + k)];
      if (s > v) { right_higher = true; break; }
      right_min = std::min(right_min, s);
    }
    const double col = (left_higher || right_higher) ? std::max(left_min, right_min) : global_min;
    const double prominence = v - col;
    if (prominence < min_prominence_px) continue;
    // The tip is the farthest raw sample under the smoothing window.
    int best = i;
    for (int k = -half; k <= half; ++k) {
      if (raw[at(i + k)] > raw[best]) best = at(i + k);
    }
    StarPeak peak;
    peak.point_px = samples[best];
    peak.distance_px = raw[best];
    peak.prominence_px = prominence;
    peak.sample = best;
    peaks.push_back(peak);
  }
  return peaks;
}

std::vector<StarPeak> StarSkeletonPeaks(const std::vector<cv::Point>& contour, const cv::Point2d& center,
                                        double blob_height_px, const StarSkeletonOptions& options) {
  return StarSkeletonPeaks(contour, center, options.contour_samples, options.smoothing_window,
                           options.min_peak_prominence * blob_height_px);
}

}  // namespace hgpt::vision
