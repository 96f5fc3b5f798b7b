#include "vision/labelling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/common/error.h"
#include "core/mocap/extremities.h"
#include "core/common/check_option.h"

namespace hgpt::vision {
namespace {

bool InUnit(double v) { return std::isfinite(v) && v > 0.0 && v < 1.0; }

double Norm(const cv::Point2d& p) { return std::hypot(p.x, p.y); }

}  // namespace

bool LabellingOptions::Check(std::string* error) const {
  constexpr auto Fail = FailField;
  if (!(full_confidence_prominence > 0.0) || !std::isfinite(full_confidence_prominence))
    return Fail(error, "full_confidence_prominence", "> 0", full_confidence_prominence);
  if (!InUnit(head_min_above_centroid))
    return Fail(error, "head_min_above_centroid", "in (0, 1)", head_min_above_centroid);
  if (!InUnit(head_max_axis_offset)) return Fail(error, "head_max_axis_offset", "in (0, 1)", head_max_axis_offset);
  if (!InUnit(head_max_below_top)) return Fail(error, "head_max_below_top", "in (0, 1)", head_max_below_top);
  if (!InUnit(feet_min_below_centroid))
    return Fail(error, "feet_min_below_centroid", "in (0, 1)", feet_min_below_centroid);
  if (!(hand_min_distance >= 0.0) || !(hand_min_distance < 1.0))
    return Fail(error, "hand_min_distance", "in [0, 1)", hand_min_distance);
  if (!(hand_min_distance_from_head >= 0.0) || !(hand_min_distance_from_head < 1.0))
    return Fail(error, "hand_min_distance_from_head", "in [0, 1)", hand_min_distance_from_head);
  if (!InUnit(pelvis_height_fraction))
    return Fail(error, "pelvis_height_fraction", "in (0, 1)", pelvis_height_fraction);
  if (!(max_jump > 0.0) || !std::isfinite(max_jump)) return Fail(error, "max_jump", "> 0", max_jump);
  if (max_track_gap_frames < 0) return Fail(error, "max_track_gap_frames", ">= 0", max_track_gap_frames);
  return true;
}

ExtremityLabeller::ExtremityLabeller(const LabellingOptions& options) : options_(options) { ThrowIfInvalid(options_); }

void ExtremityLabeller::Reset() { tracks_ = {}; }

bool ExtremityLabeller::HasTrack(int label) const {
  return label >= 0 && label < kNumExtremities && tracks_[static_cast<size_t>(label)].active;
}

void ExtremityLabeller::SkipFrame() {
  for (Track& t : tracks_) {
    if (!t.active) continue;
    if (++t.frames_unseen > options_.max_track_gap_frames) t = Track{};
  }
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
  // Where a track expects its point this frame (body frame, blob heights).
  const auto predict = [](const Track& t) {
    const double steps = std::min(t.frames_unseen + 1, 2);
    return t.offset + t.velocity * steps;
  };

  // A tip on the image border is where the body is cut off, not an extremity.
  std::vector<int> candidates;
  for (int i = 0; i < static_cast<int>(report.peaks.size()); ++i) {
    const cv::Point2d& p = report.peaks[i].point_px;
    if (p.x > 1.0 && p.y > 1.0 && p.x < size.width - 2.0 && p.y < size.height - 2.0) candidates.push_back(i);
  }
  std::vector<bool> used(report.peaks.size(), false);

  std::array<int, kNumExtremities> chosen;
  chosen.fill(-1);

  // Head: above the centroid, near the body axis, nearest the upward vertical.
  double best_angle = 1e9;
  int head = -1;
  for (int i : candidates) {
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

  // Feet: the two lowest candidates well below the centroid.
  std::vector<int> feet;
  for (int i : candidates) {
    if (!used[i] && report.peaks[i].point_px.y - c.y >= options_.feet_min_below_centroid * height) feet.push_back(i);
  }
  std::sort(feet.begin(), feet.end(),
            [&](int a, int b) { return report.peaks[a].point_px.y > report.peaks[b].point_px.y; });
  if (feet.size() > 2) feet.resize(2);
  for (int i : feet) used[i] = true;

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
  // assignment nearest the predictions; a label without history costs the
  // jump limit, so a point goes to it only when it is far from the other.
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
      return t.active ? Norm(offset_of(report.peaks[peak]) - predict(t)) : options_.max_jump;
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
      if (track.active && Norm(offset - predict(track)) > options_.max_jump) accepted = false;
    }
    if (!accepted) {
      obs->visible[label] = false;
      obs->confidence[label] = 0.0;
      obs->points_px[label] = Vec2::Zero();
      if (track.active && ++track.frames_unseen > options_.max_track_gap_frames) track = Track{};
      continue;
    }
    const StarPeak& p = report.peaks[peak];
    obs->visible[label] = true;
    obs->confidence[label] = confidence_of(p);
    obs->points_px[label] = Vec2(p.point_px.x, p.point_px.y);
    if (track.active) {
      const double steps = track.frames_unseen + 1;
      track.velocity = 0.5 * track.velocity + 0.5 * (offset - track.offset) * (1.0 / steps);
    } else {
      track.velocity = cv::Point2d(0, 0);
    }
    track.active = true;
    track.offset = offset;
    track.frames_unseen = 0;
  }

  // Pelvis: a fixed fraction of the body height below the head top, in the
  // middle of the silhouette's run on that row nearest the centroid.
  const int bottom = report.blob_box.y + report.blob_box.height - 1;
  const double top = obs->visible[kHeadIndex] ? obs->points_px[kHeadIndex].y() : report.blob_box.y;
  const int row = std::clamp(static_cast<int>(std::lround(top + options_.pelvis_height_fraction * (bottom - top))),
                             0, size.height - 1);
  const uchar* pixels = report.silhouette.ptr<uchar>(row);
  double pelvis_x = c.x;
  double best_gap = 1e18;
  for (int x = 0; x < size.width;) {
    if (pixels[x] == 0) {
      ++x;
      continue;
    }
    const int start = x;
    while (x < size.width && pixels[x] != 0) ++x;
    const int end = x - 1;
    const double gap = c.x < start ? start - c.x : (c.x > end ? c.x - end : 0.0);
    if (gap < best_gap) {
      best_gap = gap;
      pelvis_x = 0.5 * (start + end);
    }
  }
  obs->points_px[kPelvisIndex] = Vec2(pelvis_x, row);
  obs->visible[kPelvisIndex] = true;
  // Measured from the head top the height is reliable; from the blob top
  // (raised hands, hair, a cut-off head) less so.
  obs->confidence[kPelvisIndex] = obs->visible[kHeadIndex] ? 1.0 : 0.5;
}

}  // namespace hgpt::vision
