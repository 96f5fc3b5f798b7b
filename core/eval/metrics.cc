#include "core/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <stdexcept>

namespace hgpt {
namespace {

template <typename Acc>
double AngleErrorImpl(const MatX& est, const MatX& truth, const std::vector<int>& columns, Acc acc) {
  if (est.rows() != truth.rows() || est.cols() != truth.cols())
    throw std::invalid_argument("angle error: estimate and truth differ in size");
  if (est.rows() == 0) throw std::invalid_argument("angle error: no frames");
  std::vector<int> cols = columns;
  if (cols.empty()) {
    for (int c = 0; c < est.cols(); ++c) cols.push_back(c);
  }
  double sum = 0.0;
  for (int r = 0; r < est.rows(); ++r) {
    for (int c : cols) sum += acc(WrapDeg180(est(r, c) - truth(r, c)));
  }
  return sum / (static_cast<double>(est.rows()) * static_cast<double>(cols.size()));
}

}  // namespace

double RmsAngleErrorDeg(const MatX& estimate_deg, const MatX& truth_deg, const std::vector<int>& columns) {
  return std::sqrt(AngleErrorImpl(estimate_deg, truth_deg, columns, [](double d) { return d * d; }));
}

double MeanAbsAngleErrorDeg(const MatX& estimate_deg, const MatX& truth_deg, const std::vector<int>& columns) {
  return AngleErrorImpl(estimate_deg, truth_deg, columns, [](double d) { return std::abs(d); });
}

std::vector<int> MovingColumns(const MatX& data, double min_std) {
  std::vector<int> cols;
  if (data.rows() == 0) return cols;
  for (int c = 0; c < data.cols(); ++c) {
    const double mean = data.col(c).mean();
    const double var = (data.col(c).array() - mean).square().mean();
    if (std::sqrt(var) > min_std) cols.push_back(c);
  }
  return cols;
}

double MeanPointErrorM(const Eigen::Matrix3Xd& estimate, const Eigen::Matrix3Xd& truth) {
  if (estimate.cols() != truth.cols() || estimate.cols() == 0)
    throw std::invalid_argument("point error: sets differ in size or are empty");
  return (estimate - truth).colwise().norm().mean();
}

double MeanViewErrorDeg(const std::vector<ViewAngles>& estimate, const std::vector<ViewAngles>& truth) {
  if (estimate.size() != truth.size() || estimate.empty())
    throw std::invalid_argument("view error: sequences differ in length or are empty");
  double sum = 0.0;
  for (size_t i = 0; i < estimate.size(); ++i) sum += ViewDistanceDeg(estimate[i], truth[i]);
  return sum / static_cast<double>(estimate.size());
}

void AccumulateDetectionError(const FrameObservation& det, const FrameObservation& truth, DetectionError* e) {
  auto add = [&](int d, int t) {
    if (!det.visible[d]) return;
    if (!truth.visible[t]) {
      ++e->spurious;
      return;
    }
    const double px = (det.points_px[d] - truth.points_px[t]).norm();
    e->sum_px += px;
    e->max_px = std::max(e->max_px, px);
    ++e->matched;
  };
  for (int j = 0; j < kNumTrackedPoints; ++j) e->truth_visible += truth.visible[j] ? 1 : 0;
  add(kHeadIndex, kHeadIndex);
  add(kPelvisIndex, kPelvisIndex);
  for (const int l : {kLeftHandIndex, kLeftFootIndex}) {
    const int r = l + 1;
    auto score = [&](int to_l, int to_r, int* n, double* sum) {
      *n = 0;
      *sum = 0.0;
      for (const auto& [d, t] : {std::pair{l, to_l}, std::pair{r, to_r}}) {
        if (det.visible[d] && truth.visible[t]) {
          ++*n;
          *sum += (det.points_px[d] - truth.points_px[t]).norm();
        }
      }
    };
    int n_straight = 0, n_swapped = 0;
    double straight = 0.0, swapped = 0.0;
    score(l, r, &n_straight, &straight);
    score(r, l, &n_swapped, &swapped);
    const bool swap = n_swapped > n_straight || (n_swapped == n_straight && swapped < straight);
    add(l, swap ? r : l);
    add(r, swap ? l : r);
  }
}

MeanSpread Summarize(const std::vector<double>& values) {
  MeanSpread s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  for (double v : values) s.mean += v;
  s.mean /= s.count;
  if (s.count > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.stddev = std::sqrt(ss / (s.count - 1));
  }
  return s;
}

}  // namespace hgpt
