#include "vision/labelling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/mocap/extremities.h"
#include "core/common/check_option.h"

namespace hgpt::vision {
namespace {

bool InUnit(double v) { return std::isfinite(v) && v > 0.0 && v < 1.0; }

double Norm(const cv::Point2d& p) { return std::hypot(p.x, p.y); }

// A row's runs of foreground pixels, first and last column (inclusive),
// within columns [x0, x1].
struct Run {
  int start = 0;
  int end = 0;
};

void RowRuns(const cv::Mat& mask, int row, int x0, int x1, std::vector<Run>* runs) {
  runs->clear();
  const uchar* pixels = mask.ptr<uchar>(row);
  for (int x = x0; x <= x1;) {
    if (pixels[x] == 0) {
      ++x;
      continue;
    }
    Run r;
    r.start = x;
    while (x <= x1 && pixels[x] != 0) ++x;
    r.end = x - 1;
    runs->push_back(r);
  }
}

// The background between two consecutive runs (inclusive columns).
std::vector<Run> InteriorGaps(const std::vector<Run>& runs) {
  std::vector<Run> gaps;
  for (size_t i = 1; i < runs.size(); ++i) gaps.push_back({runs[i - 1].end + 1, runs[i].start - 1});
  return gaps;
}

// The middle of the run on `row` that holds x, else of the run nearest it;
// x itself when the row is empty.
double RunMiddleNear(const cv::Mat& mask, int row, int x0, int x1, double x) {
  std::vector<Run> runs;
  RowRuns(mask, row, x0, x1, &runs);
  double best_gap = 1e18;
  double middle = x;
  for (const Run& r : runs) {
    const double gap = x < r.start ? r.start - x : (x > r.end ? x - r.end : 0.0);
    if (gap < best_gap) {
      best_gap = gap;
      middle = 0.5 * (r.start + r.end);
    }
  }
  return middle;
}

// A filter's predicted measurement (its predicted state, before this
// frame's correction) and, when asked, that measurement's covariance
// H P- H^T + R.
cv::Point2d Prediction(const cv::KalmanFilter& f, cv::Matx22d* innovation_covariance) {
  if (innovation_covariance != nullptr) {
    const cv::Mat s = f.measurementMatrix * f.errorCovPre * f.measurementMatrix.t() + f.measurementNoiseCov;
    *innovation_covariance = cv::Matx22d(s.at<double>(0, 0), s.at<double>(0, 1), s.at<double>(1, 0), s.at<double>(1, 1));
  }
  return {f.statePre.at<double>(0), f.statePre.at<double>(1)};
}

}  // namespace

const char* PelvisSourceName(PelvisSource source) {
  switch (source) {
    case PelvisSource::kLegSplit:
      return "leg_split";
    case PelvisSource::kHeightFraction:
      return "height_fraction";
  }
  return "unknown";
}

PelvisEstimate EstimatePelvis(const cv::Mat& silhouette, const cv::Rect& blob_box, const cv::Point2d& centroid_px,
                              std::optional<double> head_top_y_px, const LabellingOptions& options) {
  if (silhouette.empty() || silhouette.type() != CV_8UC1)
    throw std::invalid_argument("EstimatePelvis: the silhouette must be a non-empty CV_8UC1 image");
  const cv::Rect box = blob_box & cv::Rect(0, 0, silhouette.cols, silhouette.rows);
  if (box.empty()) throw std::invalid_argument("EstimatePelvis: the blob box is outside the silhouette");
  const int x0 = box.x, x1 = box.x + box.width - 1;
  const int bottom = box.y + box.height - 1;
  PelvisEstimate e;
  e.top_px = head_top_y_px ? std::clamp(*head_top_y_px, 0.0, static_cast<double>(bottom)) : box.y;
  e.bottom_px = bottom;
  const double height = std::max(1.0, e.bottom_px - e.top_px);

  // The fixed fraction: the fallback. From the head top the height is
  // reliable; from the blob top (raised hands, hair, a cut-off head) less so.
  const auto fallback = [&](std::string reason) {
    const int row = std::clamp(static_cast<int>(std::lround(e.top_px + options.pelvis_height_fraction * height)),
                               box.y, bottom);
    e.point_px = cv::Point2d(RunMiddleNear(silhouette, row, x0, x1, centroid_px.x), row);
    e.source = PelvisSource::kHeightFraction;
    e.confidence = head_top_y_px ? 1.0 : 0.5;
    e.fallback_reason = std::move(reason);
    return e;
  };
  if (!options.pelvis_from_shape) return fallback("pelvis_from_shape is off");

  // The gap between the legs: the widest background run between two
  // foreground runs on the lowest row that has one, at most up to the leg
  // zone (docs/detector.md: Pelvis from the shape).
  std::vector<Run> runs;
  const int zone_row = static_cast<int>(std::ceil(e.top_px + options.pelvis_leg_zone * height));
  Run gap{0, -1};
  int row = bottom;
  for (; row >= std::max(zone_row, box.y); --row) {
    RowRuns(silhouette, row, x0, x1, &runs);
    for (const Run& g : InteriorGaps(runs))
      if (g.end - g.start > gap.end - gap.start) gap = g;
    if (gap.end >= gap.start) break;
  }
  if (gap.end < gap.start) return fallback("no gap between the legs below the leg zone");

  // Follow it up: each row's widest interior gap that overlaps the one below.
  // It ends where foreground closes it: the leg split.
  const int start_row = row;
  for (; row > box.y; --row) {
    RowRuns(silhouette, row - 1, x0, x1, &runs);
    Run next{0, -1};
    for (const Run& g : InteriorGaps(runs))
      if (g.start <= gap.end && g.end >= gap.start && g.end - g.start > next.end - next.start) next = g;
    if (next.end < next.start) {
      // Background above the gap that is not between two runs: the gap
      // opened to the outside, so it was not between the legs.
      const bool opens = runs.empty() || runs.front().start > gap.start || runs.back().end < gap.end;
      if (opens) return fallback("the gap between the legs opens to the outside");
      break;
    }
    gap = next;
  }
  e.split_y_px = row - 0.5;
  e.split_x_px = 0.5 * (gap.start + gap.end);
  e.gap_rows = start_row - row + 1;
  const double split_fraction = (e.split_y_px - e.top_px) / height;
  if (split_fraction < options.pelvis_split_min || split_fraction > options.pelvis_split_max) {
    char reason[128];
    std::snprintf(reason, sizeof reason, "the legs split at %.2f of the height, outside [%.2f, %.2f]", split_fraction,
                  options.pelvis_split_min, options.pelvis_split_max);
    return fallback(reason);
  }

  // Anchored by the head top and the leg split; x the middle of the torso's
  // run on that row nearest the split.
  const double y = e.top_px + options.pelvis_split_fraction * (e.split_y_px - e.top_px);
  const int pelvis_row = std::clamp(static_cast<int>(std::lround(y)), box.y, bottom);
  e.point_px = cv::Point2d(RunMiddleNear(silhouette, pelvis_row, x0, x1, e.split_x_px), y);
  e.source = PelvisSource::kLegSplit;
  e.confidence = head_top_y_px ? 0.5 : 0.25;
  return e;
}


double TopRowRunWidth(const cv::Mat& silhouette, double x) {
  if (silhouette.empty() || silhouette.type() != CV_8UC1)
    throw std::invalid_argument("TopRowRunWidth: the silhouette must be a non-empty 8-bit mask");
  const int cx = std::clamp(static_cast<int>(std::lround(x)), 0, silhouette.cols - 1);
  const uchar* row = silhouette.ptr<uchar>(0);
  if (row[cx] == 0) return 0.0;
  int left = cx, right = cx;
  while (left > 0 && row[left - 1] != 0) --left;
  while (right + 1 < silhouette.cols && row[right + 1] != 0) ++right;
  return right - left + 1;
}

bool CutByBottom(const cv::Rect& box, cv::Size image) { return box.y + box.height >= image.height; }

bool CutBySideOrBottom(const cv::Rect& box, cv::Size image) {
  return box.x <= 0 || box.x + box.width >= image.width || CutByBottom(box, image);
}

bool LabellingOptions::Check(std::string* error) const {
  constexpr auto Fail = FailField;
  if (!(full_confidence_prominence > 0.0) || !std::isfinite(full_confidence_prominence))
    return Fail(error, "full_confidence_prominence", "> 0", full_confidence_prominence);
  if (!InUnit(head_min_above_centroid))
    return Fail(error, "head_min_above_centroid", "in (0, 1)", head_min_above_centroid);
  if (!InUnit(head_max_axis_offset)) return Fail(error, "head_max_axis_offset", "in (0, 1)", head_max_axis_offset);
  if (!InUnit(head_max_below_top)) return Fail(error, "head_max_below_top", "in (0, 1)", head_max_below_top);
  if (!(head_on_top_row_max_width >= 0.0 && head_on_top_row_max_width < 1.0))
    return Fail(error, "head_on_top_row_max_width", "in [0, 1)", head_on_top_row_max_width);
  if (!(top_row_head_confidence > 0.0 && top_row_head_confidence <= 1.0))
    return Fail(error, "top_row_head_confidence", "in (0, 1]", top_row_head_confidence);
  if (!InUnit(feet_min_below_centroid))
    return Fail(error, "feet_min_below_centroid", "in (0, 1)", feet_min_below_centroid);
  if (!(hand_min_distance >= 0.0) || !(hand_min_distance < 1.0))
    return Fail(error, "hand_min_distance", "in [0, 1)", hand_min_distance);
  if (!(hand_min_distance_from_head >= 0.0) || !(hand_min_distance_from_head < 1.0))
    return Fail(error, "hand_min_distance_from_head", "in [0, 1)", hand_min_distance_from_head);
  if (!InUnit(pelvis_split_fraction))
    return Fail(error, "pelvis_split_fraction", "in (0, 1)", pelvis_split_fraction);
  if (!InUnit(pelvis_leg_zone)) return Fail(error, "pelvis_leg_zone", "in (0, 1)", pelvis_leg_zone);
  if (!InUnit(pelvis_split_min)) return Fail(error, "pelvis_split_min", "in (0, 1)", pelvis_split_min);
  if (!InUnit(pelvis_split_max) || !(pelvis_split_max > pelvis_split_min))
    return Fail(error, "pelvis_split_max", "in (pelvis_split_min, 1)", pelvis_split_max);
  if (!InUnit(pelvis_height_fraction))
    return Fail(error, "pelvis_height_fraction", "in (0, 1)", pelvis_height_fraction);
  if (!(max_jump > 0.0) || !std::isfinite(max_jump)) return Fail(error, "max_jump", "> 0", max_jump);
  if (max_track_gap_frames < 0) return Fail(error, "max_track_gap_frames", ">= 0", max_track_gap_frames);
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(kalman_measurement_sigma))
    return Fail(error, "kalman_measurement_sigma", "> 0", kalman_measurement_sigma);
  if (!positive(kalman_acceleration_sigma))
    return Fail(error, "kalman_acceleration_sigma", "> 0", kalman_acceleration_sigma);
  if (!positive(kalman_initial_velocity_sigma))
    return Fail(error, "kalman_initial_velocity_sigma", "> 0", kalman_initial_velocity_sigma);
  if (!positive(kalman_gate_chi2)) return Fail(error, "kalman_gate_chi2", "> 0", kalman_gate_chi2);
  if (predicted_frames < 0 || predicted_frames > max_track_gap_frames)
    return Fail(error, "predicted_frames", "in [0, max_track_gap_frames]", predicted_frames);
  if (!(predicted_confidence_factor > 0.0 && predicted_confidence_factor <= 1.0))
    return Fail(error, "predicted_confidence_factor", "in (0, 1]", predicted_confidence_factor);
  return true;
}

ExtremityLabeller::ExtremityLabeller(const LabellingOptions& options) : options_(options) { ThrowIfInvalid(options_); }

ExtremityLabeller::Track::Track(const Track& other) { *this = other; }

ExtremityLabeller::Track& ExtremityLabeller::Track::operator=(const Track& other) {
  if (this == &other) return *this;
  active = other.active;
  frames_unseen = other.frames_unseen;
  confidence = other.confidence;
  const cv::KalmanFilter& o = other.filter;
  cv::KalmanFilter& f = filter;
  for (auto [to, from] : {std::pair{&f.statePre, &o.statePre}, {&f.statePost, &o.statePost},
                          {&f.transitionMatrix, &o.transitionMatrix}, {&f.controlMatrix, &o.controlMatrix},
                          {&f.measurementMatrix, &o.measurementMatrix}, {&f.processNoiseCov, &o.processNoiseCov},
                          {&f.measurementNoiseCov, &o.measurementNoiseCov}, {&f.errorCovPre, &o.errorCovPre},
                          {&f.gain, &o.gain}, {&f.errorCovPost, &o.errorCovPost}, {&f.temp1, &o.temp1},
                          {&f.temp2, &o.temp2}, {&f.temp3, &o.temp3}, {&f.temp4, &o.temp4}, {&f.temp5, &o.temp5}})
    *to = from->clone();
  return *this;
}

void ExtremityLabeller::Reset() {
  for (Track& t : tracks_) t = Track{};
  last_pelvis_ = PelvisEstimate{};
}

bool ExtremityLabeller::HasTrack(int label) const {
  return label >= 0 && label < kNumExtremities && tracks_[static_cast<size_t>(label)].active;
}

std::optional<cv::Point2d> ExtremityLabeller::PredictedOffset(int label, cv::Matx22d* innovation_covariance) const {
  if (label < 0 || label >= kNumExtremities)
    throw std::invalid_argument("ExtremityLabeller::PredictedOffset: label " + std::to_string(label) + " out of range");
  const Track& t = tracks_[static_cast<size_t>(label)];
  if (!t.active) return std::nullopt;
  return Prediction(t.filter, innovation_covariance);
}

void ExtremityLabeller::StartTrack(Track* track, const cv::Point2d& offset) const {
  // Constant velocity, one frame a step; the acceleration noise as a
  // velocity change per frame (discrete white-noise acceleration).
  cv::KalmanFilter& f = track->filter;
  f.init(4, 2, 0, CV_64F);
  f.transitionMatrix = (cv::Mat_<double>(4, 4) << 1, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1, 0, 0, 0, 0, 1);
  f.measurementMatrix = (cv::Mat_<double>(2, 4) << 1, 0, 0, 0, 0, 1, 0, 0);
  const double qa = options_.kalman_acceleration_sigma * options_.kalman_acceleration_sigma;
  f.processNoiseCov = (cv::Mat_<double>(4, 4) << 0.25, 0, 0.5, 0, 0, 0.25, 0, 0.5, 0.5, 0, 1, 0, 0, 0.5, 0, 1) * qa;
  const double r = options_.kalman_measurement_sigma * options_.kalman_measurement_sigma;
  f.measurementNoiseCov = cv::Mat::eye(2, 2, CV_64F) * r;
  const double v = options_.kalman_initial_velocity_sigma * options_.kalman_initial_velocity_sigma;
  f.errorCovPost = (cv::Mat_<double>(4, 4) << r, 0, 0, 0, 0, r, 0, 0, 0, 0, v, 0, 0, 0, 0, v);
  f.statePost = (cv::Mat_<double>(4, 1) << offset.x, offset.y, 0, 0);
  f.predict();  // to the coming frame
  track->active = true;
  track->frames_unseen = 0;
}

double ExtremityLabeller::GateDistance2(const Track& track, const cv::Point2d& offset) const {
  cv::Matx22d s;
  const cv::Point2d predicted = Prediction(track.filter, &s);
  const cv::Vec2d d(offset.x - predicted.x, offset.y - predicted.y);
  return (d.t() * s.inv() * d)(0);
}

void ExtremityLabeller::Miss(Track* track) const {
  if (!track->active) return;
  if (++track->frames_unseen > options_.max_track_gap_frames) {
    *track = Track{};
    return;
  }
  track->filter.predict();  // no measurement: the prediction is the state, one more frame on
}

void ExtremityLabeller::SkipFrame() {
  for (Track& t : tracks_) Miss(&t);
}

void ExtremityLabeller::Label(const DetectorReport& report, FrameObservation* obs) {
  if (report.silhouette.empty()) throw std::invalid_argument("ExtremityLabeller::Label: the report has no silhouette");
  const double height = std::max(1, report.blob_box.height);
  const cv::Point2d c = report.centroid_px;
  const cv::Size size = report.silhouette.size();
  const auto offset_of = [&](const StarPeak& p) { return (p.point_px - c) * (1.0 / height); };
  const auto confidence_of = [&](const StarPeak& p) {
    return std::min(1.0, p.prominence_px / (options_.full_confidence_prominence * height));
  };

  // A tip on the image border is where the body is cut off, not an extremity,
  // except a head on the top row (head_on_top_row_max_width).
  const auto on_top_row = [](const StarPeak& p) { return !(p.point_px.y > 1.0); };
  std::vector<int> candidates, head_candidates;
  for (int i = 0; i < static_cast<int>(report.peaks.size()); ++i) {
    const cv::Point2d& p = report.peaks[i].point_px;
    if (!(p.x > 1.0 && p.x < size.width - 2.0 && p.y < size.height - 2.0)) continue;
    if (!on_top_row(report.peaks[i])) {
      candidates.push_back(i);
      head_candidates.push_back(i);
    } else if (TopRowRunWidth(report.silhouette, p.x) <= options_.head_on_top_row_max_width * height) {
      head_candidates.push_back(i);
    }
  }
  std::vector<bool> used(report.peaks.size(), false);

  std::array<int, kNumExtremities> chosen;
  chosen.fill(-1);

  // Head: above the centroid, near the body axis, nearest the upward vertical.
  double best_angle = 1e9;
  int head = -1;
  for (int i : head_candidates) {
    const cv::Point2d d = report.peaks[i].point_px - c;
    if (-d.y < options_.head_min_above_centroid * height) continue;
    if (std::abs(d.x) > options_.head_max_axis_offset * height) continue;
    if (report.peaks[i].point_px.y - report.blob_box.y > options_.head_max_below_top * height) continue;
    const double angle = std::atan2(std::abs(d.x), -d.y);
    if (angle < best_angle) {
      best_angle = angle;
      head = i;
    }
  }
  if (head >= 0) used[head] = true;

  // Feet: the two lowest candidates well below the centroid. When the blob
  // is cut by the bottom of the image they are dropped, labelled neither feet
  // nor hands (docs/detector.md: A body cut by the image border).
  const bool no_feet = options_.no_feet_when_cut_below && CutByBottom(report.blob_box, size);
  std::vector<int> feet;
  for (int i : candidates) {
    if (!used[i] && report.peaks[i].point_px.y - c.y >= options_.feet_min_below_centroid * height) feet.push_back(i);
  }
  std::sort(feet.begin(), feet.end(),
            [&](int a, int b) { return report.peaks[a].point_px.y > report.peaks[b].point_px.y; });
  if (feet.size() > 2) feet.resize(2);
  for (int i : feet) used[i] = true;
  if (no_feet) feet.clear();

  // Hands: the two most prominent remaining candidates far enough out.
  std::vector<int> hands;
  for (int i : candidates) {
    if (used[i] || report.peaks[i].distance_px < options_.hand_min_distance * height) continue;
    if (head >= 0 && cv::norm(report.peaks[i].point_px - report.peaks[head].point_px) <
                         options_.hand_min_distance_from_head * height)
      continue;
    hands.push_back(i);
  }
  std::sort(hands.begin(), hands.end(),
            [&](int a, int b) { return report.peaks[a].prominence_px > report.peaks[b].prominence_px; });
  if (hands.size() > 2) hands.resize(2);

  // Labels of a pair: geometric (image x) without history, otherwise the
  // assignment nearest the predictions in Mahalanobis distance; a label
  // without history costs the gate, so a point goes to it only when it is
  // outside the other's.
  const auto assign_pair = [&](const std::vector<int>& found, int label_a, int label_b) {
    const Track& ta = tracks_[label_a];
    const Track& tb = tracks_[label_b];
    if (found.empty()) return;
    if (!ta.active && !tb.active) {
      if (found.size() == 2) {
        const bool first_left = report.peaks[found[0]].point_px.x <= report.peaks[found[1]].point_px.x;
        chosen[label_a] = first_left ? found[0] : found[1];
        chosen[label_b] = first_left ? found[1] : found[0];
      } else {
        chosen[report.peaks[found[0]].point_px.x <= c.x ? label_a : label_b] = found[0];
      }
      return;
    }
    const auto cost = [&](const Track& t, int peak) {
      return std::sqrt(t.active ? GateDistance2(t, offset_of(report.peaks[peak])) : options_.kalman_gate_chi2);
    };
    if (found.size() == 2) {
      const double direct = cost(ta, found[0]) + cost(tb, found[1]);
      const double swapped = cost(ta, found[1]) + cost(tb, found[0]);
      chosen[label_a] = direct <= swapped ? found[0] : found[1];
      chosen[label_b] = direct <= swapped ? found[1] : found[0];
    } else {
      chosen[cost(ta, found[0]) <= cost(tb, found[0]) ? label_a : label_b] = found[0];
    }
  };
  chosen[kHeadIndex] = head;
  assign_pair(hands, kLeftHandIndex, kRightHandIndex);
  assign_pair(feet, kLeftFootIndex, kRightFootIndex);

  for (int label = 0; label < kNumExtremities; ++label) {
    Track& track = tracks_[label];
    const int peak = chosen[label];
    bool accepted = peak >= 0;
    cv::Point2d offset;
    if (accepted) {
      offset = offset_of(report.peaks[peak]);
      // The filter's gate, and the hard limit on a jump.
      if (track.active) {
        const std::optional<cv::Point2d> predicted = PredictedOffset(label);
        accepted = Norm(offset - *predicted) <= options_.max_jump &&
                   GateDistance2(track, offset) <= options_.kalman_gate_chi2;
      }
    }
    if (!accepted) {
      obs->visible[label] = false;
      obs->confidence[label] = 0.0;
      obs->points_px[label] = Vec2::Zero();
      const bool was_active = track.active;
      const std::optional<cv::Point2d> predicted = was_active ? PredictedOffset(label) : std::nullopt;
      Miss(&track);
      // Reported at the prediction for a few frames, with less confidence
      // (not a foot below the picture).
      const bool foot = label == kLeftFootIndex || label == kRightFootIndex;
      if (predicted && track.active && track.frames_unseen <= options_.predicted_frames && !(foot && no_feet)) {
        const cv::Point2d p = c + *predicted * height;
        if (p.x >= 0.0 && p.y >= 0.0 && p.x <= size.width - 1.0 && p.y <= size.height - 1.0) {
          obs->visible[label] = true;
          obs->points_px[label] = Vec2(p.x, p.y);
          obs->confidence[label] =
              track.confidence * std::pow(options_.predicted_confidence_factor, track.frames_unseen);
        }
      }
      continue;
    }
    const StarPeak& p = report.peaks[peak];
    obs->visible[label] = true;
    // A head on the top row is cut there: its top may be higher.
    obs->confidence[label] = confidence_of(p) * (on_top_row(p) ? options_.top_row_head_confidence : 1.0);
    obs->points_px[label] = Vec2(p.point_px.x, p.point_px.y);
    if (track.active) {
      track.filter.correct((cv::Mat_<double>(2, 1) << offset.x, offset.y));
      track.filter.predict();  // to the coming frame
      track.frames_unseen = 0;
    } else {
      StartTrack(&track, offset);
    }
    track.confidence = obs->confidence[label];
  }

  // Pelvis from the shape, the fixed fraction when the shape gives no answer.
  const std::optional<double> head_top =
      obs->visible[kHeadIndex] && chosen[kHeadIndex] >= 0 ? std::optional<double>(obs->points_px[kHeadIndex].y())
                                                          : std::nullopt;
  last_pelvis_ = EstimatePelvis(report.silhouette, report.blob_box, c, head_top, options_);
  if (options_.no_pelvis_when_cut && CutBySideOrBottom(report.blob_box, size)) return;
  obs->points_px[kPelvisIndex] = Vec2(last_pelvis_.point_px.x, last_pelvis_.point_px.y);
  obs->visible[kPelvisIndex] = true;
  obs->confidence[kPelvisIndex] = last_pelvis_.confidence;
}

}  // namespace hgpt::vision
