#include "vision/silhouette_detector.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/common/error.h"
#include "core/mocap/extremities.h"
#include "vision/options_check.h"

namespace hgpt::vision {
namespace {

constexpr int kHead = static_cast<int>(Extremity::kHead);
constexpr int kLeftHand = static_cast<int>(Extremity::kLeftHand);
constexpr int kRightHand = static_cast<int>(Extremity::kRightHand);
constexpr int kLeftFoot = static_cast<int>(Extremity::kLeftFoot);
constexpr int kRightFoot = static_cast<int>(Extremity::kRightFoot);

using internal::FormatNumber;
constexpr auto Fail = internal::FailField;

bool InUnit(double v) { return std::isfinite(v) && v > 0.0 && v < 1.0; }
bool ValidRate(double v) { return v == -1.0 || (std::isfinite(v) && v >= 0.0 && v <= 1.0); }

// Foreground mask (0/255, CV_8UC1) of a caller's mask: any non-zero channel.
cv::Mat MaskToBinary(const cv::Mat& mask) {
  if (mask.empty()) throw std::invalid_argument("SilhouetteDetector::DetectInMask: empty mask");
  if (mask.channels() > 4)
    throw std::invalid_argument("SilhouetteDetector::DetectInMask: expected 1 to 4 channels (got " +
                                std::to_string(mask.channels()) + ")");
  std::vector<cv::Mat> planes;
  cv::split(mask, planes);
  cv::Mat out = cv::Mat::zeros(mask.size(), CV_8UC1);
  for (const cv::Mat& plane : planes) {
    cv::Mat nonzero;
    cv::compare(plane, 0, nonzero, cv::CMP_NE);
    out |= nonzero;
  }
  return out;
}

double Norm(const cv::Point2d& p) { return std::hypot(p.x, p.y); }

}  // namespace

bool DetectorOptions::Check(std::string* error) const {
  if (background_method != BackgroundMethod::kMog2 && background_method != BackgroundMethod::kKnn)
    return Fail(error, "background_method", "kMog2 or kKnn", static_cast<int>(background_method));
  if (history <= 0) return Fail(error, "history", "> 0", history);
  if (!(mog2_var_threshold > 0.0) || !std::isfinite(mog2_var_threshold))
    return Fail(error, "mog2_var_threshold", "> 0", mog2_var_threshold);
  if (!(knn_dist2_threshold > 0.0) || !std::isfinite(knn_dist2_threshold))
    return Fail(error, "knn_dist2_threshold", "> 0", knn_dist2_threshold);
  if (warmup_frames < 0) return Fail(error, "warmup_frames", ">= 0", warmup_frames);
  if (!ValidRate(warmup_learning_rate))
    return Fail(error, "warmup_learning_rate", "-1 or in [0, 1]", warmup_learning_rate);
  if (!ValidRate(learning_rate)) return Fail(error, "learning_rate", "-1 or in [0, 1]", learning_rate);
  if (foreground_threshold < 1 || foreground_threshold > 255)
    return Fail(error, "foreground_threshold", "in [1, 255]", foreground_threshold);
  if (open_kernel_px < 0) return Fail(error, "open_kernel_px", ">= 0", open_kernel_px);
  if (close_kernel_px < 0) return Fail(error, "close_kernel_px", ">= 0", close_kernel_px);
  if (!(min_blob_area_px > 0.0) || !std::isfinite(min_blob_area_px))
    return Fail(error, "min_blob_area_px", "> 0", min_blob_area_px);
  if (!(several_blobs_min_fraction > 0.0 && several_blobs_min_fraction <= 1.0))
    return Fail(error, "several_blobs_min_fraction", "in (0, 1]", several_blobs_min_fraction);
  if (!StarSkeletonOptions::Check(error)) return false;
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

// ---------------------------------------------------------------------------

SilhouetteDetector::SilhouetteDetector(const DetectorOptions& options) : options_(options) { ThrowIfInvalid(options_); }
SilhouetteDetector::~SilhouetteDetector() = default;
SilhouetteDetector::SilhouetteDetector(SilhouetteDetector&&) noexcept = default;
SilhouetteDetector& SilhouetteDetector::operator=(SilhouetteDetector&&) noexcept = default;

void SilhouetteDetector::Reset() {
  model_.reset();
  model_size_ = cv::Size();
  frames_learned_ = 0;
  exposure_reference_.release();
  frames_since_reference_ = 0;
  tracks_ = {};
}

bool SilhouetteDetector::IsWarmedUp() const { return model_ && frames_learned_ >= options_.warmup_frames; }

std::string SilhouetteDetector::Name() const { return "silhouette"; }

void SilhouetteDetector::EnsureModel(const cv::Mat& bgr) {
  if (model_ && bgr.size() == model_size_) return;
  Reset();
  if (options_.background_method == BackgroundMethod::kMog2) {
    model_ = cv::createBackgroundSubtractorMOG2(options_.history, options_.mog2_var_threshold,
                                                options_.detect_shadows);
  } else {
    model_ = cv::createBackgroundSubtractorKNN(options_.history, options_.knn_dist2_threshold,
                                               options_.detect_shadows);
  }
  model_size_ = bgr.size();
}

void SilhouetteDetector::LearnBackground(const cv::Mat& image, double learning_rate) {
  if (image.empty()) throw std::invalid_argument("SilhouetteDetector::LearnBackground: empty image");
  if (!ValidRate(learning_rate))
    throw std::invalid_argument("SilhouetteDetector::LearnBackground: learning_rate must be -1 or in [0, 1] (got " +
                                FormatNumber(learning_rate) + ")");
  const cv::Mat bgr = ToBgr8(image);
  EnsureModel(bgr);
  cv::Mat unused;
  model_->apply(bgr, unused, learning_rate);
  ++frames_learned_;
}

void SilhouetteDetector::LearnEmptyScene(const cv::Mat& image) { LearnBackground(image); }

cv::Mat SilhouetteDetector::CompensateExposure(const cv::Mat& bgr) {
  // The reference is the model's background image, refreshed now and then so
  // that it follows slow changes the model has learned.
  constexpr int kRefreshFrames = 100;
  if (exposure_reference_.empty() || ++frames_since_reference_ >= kRefreshFrames) {
    cv::Mat background;
    model_->getBackgroundImage(background);
    if (background.size() == bgr.size() && background.type() == CV_8UC3) exposure_reference_ = background;
    frames_since_reference_ = 0;
  }
  if (exposure_reference_.empty()) return bgr;

  // Camera tone curves make the change depend on the intensity (a white wall
  // +8 %, a dark floor +40 %), so a gain is not enough: per channel, the
  // median frame value of the pixels whose background value falls in each of
  // 32 bins gives a monotone brightness transfer function, inverted into a
  // LUT. A person covers a minority of each bin's pixels; the median ignores them.
  constexpr int kBins = 32;
  constexpr int kMinSamples = 12;
  const int step = std::max(1, std::min(bgr.cols, bgr.rows) / 96);
  std::array<std::array<std::vector<uchar>, kBins>, 3> frame_values;
  std::array<std::array<double, kBins>, 3> reference_sum{};
  for (int y = step / 2; y < bgr.rows; y += step) {
    const cv::Vec3b* f = bgr.ptr<cv::Vec3b>(y);
    const cv::Vec3b* r = exposure_reference_.ptr<cv::Vec3b>(y);
    for (int x = step / 2; x < bgr.cols; x += step) {
      for (int c = 0; c < 3; ++c) {
        const int bin = r[x][c] * kBins / 256;
        frame_values[c][bin].push_back(f[x][c]);
        reference_sum[c][bin] += r[x][c];
      }
    }
  }
  cv::Mat lut(1, 256, CV_8UC3);
  for (int c = 0; c < 3; ++c) {
    std::vector<double> from, to;  // frame value -> background value
    for (int b = 0; b < kBins; ++b) {
      std::vector<uchar>& v = frame_values[c][b];
      if (static_cast<int>(v.size()) < kMinSamples) continue;
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      const double median = v[v.size() / 2];
      // Monotone: a brighter background never maps from a darker frame value.
      if (!from.empty() && median <= from.back()) continue;
      from.push_back(median);
      to.push_back(reference_sum[c][b] / static_cast<double>(v.size()));
    }
    if (from.size() < 2) return bgr;
    for (int value = 0; value < 256; ++value) {
      double mapped;
      if (value <= from.front()) {
        mapped = to.front() + (value - from.front());
      } else if (value >= from.back()) {
        mapped = to.back() + (value - from.back());
      } else {
        const size_t k = static_cast<size_t>(std::upper_bound(from.begin(), from.end(), value) - from.begin());
        const double t = (value - from[k - 1]) / (from[k] - from[k - 1]);
        mapped = to[k - 1] + t * (to[k] - to[k - 1]);
      }
      lut.at<cv::Vec3b>(0, value)[c] = cv::saturate_cast<uchar>(mapped);
    }
  }
  cv::Mat out;
  cv::LUT(bgr, lut, out);
  return out;
}

Detection SilhouetteDetector::Detect(const cv::Mat& image, uint64_t frame_index, int64_t time_ns) {
  if (image.empty()) throw std::invalid_argument("SilhouetteDetector::Detect: empty image");
  const cv::Mat bgr = ToBgr8(image);
  EnsureModel(bgr);
  cv::Mat raw;
  if (frames_learned_ < options_.warmup_frames) {
    model_->apply(bgr, raw, options_.warmup_learning_rate);
    ++frames_learned_;
    Detection d;
    d.observation.frame_index = frame_index;
    d.observation.time_ns = time_ns;
    d.report.status = DetectionStatus::kWarmingUp;
    d.image = bgr;
    AgeTracks();
    return d;
  }
  const cv::Mat matched = options_.compensate_exposure ? CompensateExposure(bgr) : bgr;
  model_->apply(matched, raw, options_.learning_rate);
  Detection d = FromMask(raw, frame_index, time_ns);
  d.image = bgr;
  return d;
}

Detection SilhouetteDetector::Process(VideoFrame frame) {
  if (frame.status != FrameStatus::kOk || frame.image.empty()) {
    Detection d;
    d.observation.frame_index = frame.frame_index;
    d.observation.time_ns = frame.time_ns;
    d.report.status = DetectionStatus::kDecodeFailure;
    AgeTracks();
    return d;
  }
  return Detect(frame.image, frame.frame_index, frame.time_ns);
}

Detection SilhouetteDetector::DetectInMask(const cv::Mat& mask, uint64_t frame_index, int64_t time_ns) {
  return FromMask(MaskToBinary(mask), frame_index, time_ns);
}

Detection SilhouetteDetector::FromMask(const cv::Mat& raw_mask, uint64_t frame_index, int64_t time_ns) {
  Detection det;
  det.observation.frame_index = frame_index;
  det.observation.time_ns = time_ns;
  DetectorReport& report = det.report;

  cv::Mat fg;
  cv::threshold(raw_mask, fg, options_.foreground_threshold - 1, 255, cv::THRESH_BINARY);
  if (options_.open_kernel_px > 0) {
    const cv::Size k(options_.open_kernel_px, options_.open_kernel_px);
    cv::morphologyEx(fg, fg, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, k));
  }
  if (options_.close_kernel_px > 0) {
    const cv::Size k(options_.close_kernel_px, options_.close_kernel_px);
    cv::morphologyEx(fg, fg, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, k));
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(fg, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);

  std::vector<int> kept;
  std::vector<double> areas;
  for (size_t i = 0; i < contours.size(); ++i) {
    const double area = cv::contourArea(contours[i]);
    if (area >= options_.min_blob_area_px) {
      kept.push_back(static_cast<int>(i));
      areas.push_back(area);
    }
  }
  report.num_blobs = static_cast<int>(kept.size());
  report.foreground = cv::Mat::zeros(fg.size(), CV_8UC1);
  for (int i : kept) cv::drawContours(report.foreground, contours, i, cv::Scalar(255), cv::FILLED);
  if (!options_.fill_holes) report.foreground &= fg;
  if (kept.empty()) {
    report.status = DetectionStatus::kNoPerson;
    AgeTracks();
    return det;
  }

  const size_t largest = static_cast<size_t>(std::max_element(areas.begin(), areas.end()) - areas.begin());
  std::vector<cv::Point>& contour = contours[static_cast<size_t>(kept[largest])];
  const cv::Moments m = cv::moments(contour);
  if (!(m.m00 > 0.0)) {
    report.status = DetectionStatus::kNoPerson;
    AgeTracks();
    return det;
  }
  double second_area = 0.0;
  for (size_t i = 0; i < areas.size(); ++i) {
    if (i != largest) second_area = std::max(second_area, areas[i]);
  }
  report.status = second_area >= options_.several_blobs_min_fraction * areas[largest] ? DetectionStatus::kSeveralBlobs
                                                                                       : DetectionStatus::kOk;
  report.blob_area_px = areas[largest];
  report.blob_box = cv::boundingRect(contour);
  report.centroid_px = cv::Point2d(m.m10 / m.m00, m.m01 / m.m00);
  report.silhouette = cv::Mat::zeros(fg.size(), CV_8UC1);
  cv::drawContours(report.silhouette, std::vector<std::vector<cv::Point>>{contour}, 0, cv::Scalar(255), cv::FILLED);
  if (!options_.fill_holes) report.silhouette &= fg;
  report.peaks = StarSkeletonPeaks(contour, report.centroid_px, report.blob_box.height, options_);
  report.contour = std::move(contour);
  LabelPoints(report, &det.observation);
  return det;
}

void SilhouetteDetector::AgeTracks() {
  for (Track& t : tracks_) {
    if (!t.active) continue;
    if (++t.frames_unseen > options_.max_track_gap_frames) t = Track{};
  }
}

void SilhouetteDetector::LabelPoints(const DetectorReport& report, FrameObservation* obs) {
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
  chosen[kHead] = head;
  assign_pair(hands, kLeftHand, kRightHand);
  assign_pair(feet, kLeftFoot, kRightFoot);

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
  const double top = obs->visible[kHead] ? obs->points_px[kHead].y() : report.blob_box.y;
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
  obs->confidence[kPelvisIndex] = obs->visible[kHead] ? 1.0 : 0.5;
}

std::unique_ptr<Detector> MakeSilhouetteDetector(const DetectorOptions& options) {
  return std::make_unique<SilhouetteDetector>(options);
}

}  // namespace hgpt::vision
