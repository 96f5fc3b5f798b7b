#include "core/eval/metrics.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <utility>
#include <stdexcept>
#include <string>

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

double ProcrustesPointErrorM(const Eigen::Matrix3Xd& estimate, const Eigen::Matrix3Xd& truth) {
  if (estimate.cols() != truth.cols() || estimate.cols() < 3)
    throw std::invalid_argument("Procrustes point error: sets differ in size or have fewer than 3 points");
  const Eigen::Matrix4d t = Eigen::umeyama(estimate, truth, /*with_scaling=*/true);
  const Eigen::Matrix3Xd aligned = (t.topLeftCorner<3, 3>() * estimate).colwise() + t.topRightCorner<3, 1>();
  return MeanPointErrorM(aligned, truth);
}

std::vector<int> LeftRightTwins(const Skeleton& skeleton) {
  const int n = skeleton.NumJoints();
  std::vector<int> twin(n);
  for (int j = 0; j < n; ++j) {
    twin[j] = j;
    const std::string& name = skeleton.joint(j).name;
    if (name.size() < 2 || (name[0] != 'l' && name[0] != 'r')) continue;
    const std::string other = (name[0] == 'l' ? "r" : "l") + name.substr(1);
    for (int k = 0; k < n; ++k)
      if (skeleton.joint(k).name == other) twin[j] = k;
  }
  return twin;
}

Eigen::Matrix3Xd MirrorLeftRight(const Eigen::Matrix3Xd& points, const std::vector<int>& twin) {
  if (static_cast<Eigen::Index>(twin.size()) != points.cols())
    throw std::invalid_argument("MirrorLeftRight: one twin per point needed");
  Eigen::Matrix3Xd out(3, points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    const int t = twin[j];
    if (t < 0 || t >= points.cols() || twin[t] != j)
      throw std::invalid_argument("MirrorLeftRight: the twins are not pairs");
    out.col(t) = Eigen::Vector3d(-points(0, j), points(1, j), points(2, j));
  }
  return out;
}

double MirrorAwarePointErrorM(const Eigen::Matrix3Xd& estimate, const Eigen::Matrix3Xd& truth,
                              const std::vector<int>& twin) {
  return std::min(MeanPointErrorM(estimate, truth), MeanPointErrorM(MirrorLeftRight(estimate, twin), truth));
}

MotionLabelScore ScoreMotionLabels(const std::vector<int>& estimate, const std::vector<int>& truth, int settle_frames) {
  if (estimate.size() != truth.size()) throw std::invalid_argument("ScoreMotionLabels: sequences differ in length");
  if (settle_frames < 0) throw std::invalid_argument("ScoreMotionLabels: settle_frames < 0");
  MotionLabelScore s;
  int right = 0, settled_right = 0;
  int since_change = 0;
  double frames_to_switch = 0.0;
  const int n = static_cast<int>(truth.size());
  for (int i = 0; i < n; ++i) {
    if (i > 0 && truth[i] != truth[i - 1] && truth[i] >= 0 && truth[i - 1] >= 0) {
      ++s.switches;
      since_change = 0;
      // The segment of this label: [i, end).
      int end = i;
      while (end < n && truth[end] == truth[i]) ++end;
      int k = end;  // first frame from which the label stays right to the end
      while (k > i && estimate[k - 1] == truth[i]) --k;
      frames_to_switch += k - i;
    }
    if (truth[i] < 0) continue;
    ++s.scored;
    right += estimate[i] == truth[i];
    if (since_change >= settle_frames) {
      ++s.settled;
      settled_right += estimate[i] == truth[i];
    }
    ++since_change;
  }
  s.accuracy = s.scored > 0 ? static_cast<double>(right) / s.scored : 0.0;
  s.settled_accuracy = s.settled > 0 ? static_cast<double>(settled_right) / s.settled : 0.0;
  s.mean_frames_to_switch = s.switches > 0 ? frames_to_switch / s.switches : 0.0;
  return s;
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
