#include "vision/target_tracker.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "core/common/check_option.h"
#include "core/common/error.h"

namespace hgpt::vision {
namespace {

std::string Fmt(const char* format, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, format, a, b, c, d);
  return buffer;
}

int Largest(const std::vector<Blob>& blobs) {
  int largest = -1;
  for (int i = 0; i < static_cast<int>(blobs.size()); ++i) {
    if (largest < 0 || blobs[static_cast<size_t>(i)].area_px > blobs[static_cast<size_t>(largest)].area_px) largest = i;
  }
  return largest;
}

}  // namespace

bool TargetOptions::Check(std::string* error) const {
  constexpr auto Fail = FailField;
  if (!std::isfinite(target_x_px)) return Fail(error, "target_x_px", "finite", target_x_px);
  if (!std::isfinite(target_y_px)) return Fail(error, "target_y_px", "finite", target_y_px);
  if (!(target_gate_heights > 0.0 && target_gate_heights <= 5.0))
    return Fail(error, "target_gate_heights", "in (0, 5]", target_gate_heights);
  if (!(target_max_area_ratio > 1.0) || !std::isfinite(target_max_area_ratio))
    return Fail(error, "target_max_area_ratio", "> 1", target_max_area_ratio);
  if (!(target_max_colour_distance > 0.0 && target_max_colour_distance <= 1.0))
    return Fail(error, "target_max_colour_distance", "in (0, 1]", target_max_colour_distance);
  if (!(target_colour_weight >= 0.0) || !std::isfinite(target_colour_weight))
    return Fail(error, "target_colour_weight", ">= 0", target_colour_weight);
  if (target_max_missed_frames < 0) return Fail(error, "target_max_missed_frames", ">= 0", target_max_missed_frames);
  return true;
}

cv::Mat BlobColourHistogram(const cv::Mat& bgr, const Blob& blob) {
  if (bgr.empty()) return {};
  if ((blob.box & cv::Rect(0, 0, bgr.cols, bgr.rows)) != blob.box)
    throw std::invalid_argument("BlobColourHistogram: the blob's box is outside the image");
  cv::Mat mask = cv::Mat::zeros(blob.box.size(), CV_8UC1);
  cv::drawContours(mask, std::vector<std::vector<cv::Point>>{blob.contour}, 0, cv::Scalar(255), cv::FILLED,
                   cv::LINE_8, cv::noArray(), 0, -blob.box.tl());
  cv::Mat hsv;
  cv::cvtColor(bgr(blob.box), hsv, cv::COLOR_BGR2HSV);
  const int channels[] = {0, 1, 2};
  const int sizes[] = {8, 4, 4};
  const float hue[] = {0, 180}, saturation[] = {0, 256}, value[] = {0, 256};
  const float* ranges[] = {hue, saturation, value};
  cv::Mat histogram;
  cv::calcHist(&hsv, 1, channels, mask, histogram, 3, sizes, ranges);
  const double total = cv::sum(histogram)[0];
  if (total > 0.0) histogram /= total;
  return histogram;
}

TargetTracker::TargetTracker(const TargetOptions& options) : options_(options) { ThrowIfInvalid(options_); }

void TargetTracker::Reset() {
  active_ = false;
  acquired_once_ = false;
  histogram_.release();
  others_px_.clear();
  missed_ = 0;
  target_id_ = -1;
  targets_started_ = 0;
}

void TargetTracker::SkipFrame() {
  if (active_ && ++missed_ > options_.target_max_missed_frames) active_ = false;
}

TargetChoice TargetTracker::Choose(const cv::Mat& bgr, const std::vector<Blob>& blobs, const WorkingScale& scale) {
  TargetChoice choice = ChooseTarget(bgr, blobs, scale);
  choice.target_id = active_ ? target_id_ : -1;
  // Where the other blobs are, for the next frame's test of a merge; while
  // merged, the intruder is still beside the target.
  others_px_.clear();
  for (int i = 0; i < static_cast<int>(blobs.size()); ++i) {
    if (i != choice.blob) others_px_.push_back(blobs[static_cast<size_t>(i)].centroid_px);
    if (i == choice.blob && choice.merged) others_px_.push_back(blobs[static_cast<size_t>(i)].centroid_px);
  }
  return choice;
}

TargetChoice TargetTracker::ChooseTarget(const cv::Mat& bgr, const std::vector<Blob>& blobs,
                                         const WorkingScale& scale) {
  TargetChoice choice;
  std::vector<cv::Mat> histograms(blobs.size());
  for (size_t i = 0; i < blobs.size(); ++i) histograms[i] = BlobColourHistogram(bgr, blobs[i]);
  const auto colour_distance = [&](size_t i) {
    if (histogram_.empty() || histograms[i].empty()) return 0.0;
    return cv::compareHist(histogram_, histograms[i], cv::HISTCMP_BHATTACHARYYA);
  };
  // `same_person`: the target lost before, found again (it keeps its number).
  const auto start = [&](int i, std::string reason, bool same_person = false) {
    const Blob& b = blobs[static_cast<size_t>(i)];
    if (!same_person || target_id_ < 0) {
      target_id_ = targets_started_++;
      choice.new_target = true;
    }
    active_ = true;
    acquired_once_ = true;
    position_px_ = b.centroid_px;
    velocity_px_ = cv::Point2d(0, 0);
    area_px_ = b.area_px;
    height_px_ = std::max(1, b.box.height);
    histogram_ = histograms[static_cast<size_t>(i)];
    missed_ = 0;
    matched_frames_ = 0;
    choice.blob = i;
    choice.position_px = b.centroid_px;
    choice.reason = std::move(reason);
    return choice;
  };

  if (!active_) {
    if (blobs.empty()) {
      choice.reason = "no blob";
      return choice;
    }
    const bool point = options_.target_x_px >= 0.0 && options_.target_y_px >= 0.0;
    if (point && !acquired_once_) {
      // The user gave the point in frame pixels; the blobs are in working pixels.
      const cv::Point2d given(options_.target_x_px, options_.target_y_px);
      const cv::Point2d p = scale.IsIdentity() ? given : scale.ToWorking(given);
      int nearest = 0;
      for (int i = 1; i < static_cast<int>(blobs.size()); ++i) {
        if (cv::norm(blobs[static_cast<size_t>(i)].centroid_px - p) <
            cv::norm(blobs[static_cast<size_t>(nearest)].centroid_px - p))
          nearest = i;
      }
      return start(nearest, Fmt("the blob nearest the target point (%.0f, %.0f)", given.x, given.y));
    }
    if (!histogram_.empty()) {
      // A target lost before: the blob that looks most like it, when one does.
      int best = -1;
      double best_distance = options_.target_max_colour_distance;
      for (size_t i = 0; i < blobs.size(); ++i) {
        const double d = colour_distance(i);
        // Clutter can share a colour; the target was a person-sized blob.
        if (blobs[i].area_px * options_.target_max_area_ratio < area_px_) continue;
        if (!histograms[i].empty() && d <= best_distance) {
          best_distance = d;
          best = static_cast<int>(i);
        }
      }
      if (best >= 0) return start(best, Fmt("found again by its colour (distance %.2f)", best_distance), true);
    }
    return start(Largest(blobs), "the largest blob (no target yet)");
  }

  const double steps = missed_ + 1.0;
  const cv::Point2d predicted = position_px_ + velocity_px_ * steps;
  const double gate_px = options_.target_gate_heights * height_px_ + cv::norm(velocity_px_) * missed_;
  int best = -1, merged = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  double best_d = 0.0, best_ratio = 1.0, best_colour = 0.0;
  for (size_t i = 0; i < blobs.size(); ++i) {
    const Blob& b = blobs[i];
    const double d_px = cv::norm(b.centroid_px - predicted);
    const double ratio = b.area_px / area_px_;
    const double colour = colour_distance(i);
    // Merged: a blob much larger than the target that covers both where the
    // target is expected and where another blob was in the last frame. A
    // larger blob alone is the target coming closer.
    const bool covers = b.box.contains(cv::Point(cvRound(predicted.x), cvRound(predicted.y)));
    const cv::Rect2d box(b.box);
    const bool another = std::any_of(others_px_.begin(), others_px_.end(),
                                     [&](const cv::Point2d& o) { return box.contains(o); });
    if (ratio > options_.target_max_area_ratio && covers && another) {
      if (merged < 0 || b.area_px > blobs[static_cast<size_t>(merged)].area_px) merged = static_cast<int>(i);
      continue;
    }
    if (d_px > gate_px || colour > options_.target_max_colour_distance) continue;
    const double cost = d_px / height_px_ + 0.5 * std::abs(std::log(ratio)) + options_.target_colour_weight * colour;
    if (cost < best_cost) {
      best_cost = cost;
      best = static_cast<int>(i);
      best_d = d_px / height_px_;
      best_ratio = ratio;
      best_colour = colour;
    }
  }

  // A target not yet confirmed (a speck of clutter, a limb of someone
  // walking in) gives way to a much larger blob; a confirmed one does not.
  const int largest = Largest(blobs);
  if (matched_frames_ < kConfirmFrames && largest >= 0 && largest != best && largest != merged &&
      blobs[static_cast<size_t>(largest)].area_px > kReplaceAreaRatio * area_px_)
    return start(largest, "the largest blob (the target was not yet confirmed)");

  if (best >= 0) {
    const Blob& b = blobs[static_cast<size_t>(best)];
    ++matched_frames_;
    const cv::Point2d step = (b.centroid_px - position_px_) * (1.0 / steps);
    velocity_px_ = 0.5 * velocity_px_ + 0.5 * step;
    position_px_ = b.centroid_px;
    // Slow updates: a blob that is the target still changes with the gait and
    // with partial occlusion, and the model must not follow one bad frame.
    area_px_ = 0.9 * area_px_ + 0.1 * b.area_px;
    height_px_ = 0.9 * height_px_ + 0.1 * std::max(1, b.box.height);
    if (!histogram_.empty() && !histograms[static_cast<size_t>(best)].empty())
      histogram_ = 0.9 * histogram_ + 0.1 * histograms[static_cast<size_t>(best)];
    missed_ = 0;
    choice.blob = best;
    choice.position_px = b.centroid_px;
    choice.reason = Fmt("cost %.2f (%.2f heights from the prediction, area x%.2f, colour %.2f)", best_cost, best_d,
                        best_ratio, best_colour);
    return choice;
  }
  ++missed_;
  choice.position_px = predicted;
  if (missed_ > options_.target_max_missed_frames) {
    active_ = false;
    choice.reason = Fmt("lost after %.0f frames without a match", missed_);
    return choice;
  }
  if (merged >= 0) {
    choice.blob = merged;
    choice.merged = true;
    choice.reason = Fmt("merged with another blob (area x%.2f): position predicted",
                        blobs[static_cast<size_t>(merged)].area_px / area_px_);
    return choice;
  }
  choice.reason = "no blob within the gate: position predicted";
  return choice;
}

}  // namespace hgpt::vision
