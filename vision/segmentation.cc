#include "vision/segmentation.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/common/check_option.h"

namespace hgpt::vision {
namespace {

bool ValidRate(double v) { return v == -1.0 || (std::isfinite(v) && v >= 0.0 && v <= 1.0); }

// `mask` widened a little: the rim of a person (or of a ghost) differs from
// the background by less than any threshold (blur, compression).
cv::Mat WidenRim(const cv::Mat& mask) {
  cv::Mat wide;
  cv::dilate(mask, wide, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
  return wide;
}

}  // namespace

bool SegmentationOptions::Check(std::string* error) const {
  constexpr auto Fail = FailField;
  if (background_method != BackgroundMethod::kMog2 && background_method != BackgroundMethod::kKnn)
    return Fail(error, "background_method", "kMog2 or kKnn", static_cast<int>(background_method));
  if (history <= 0) return Fail(error, "history", "> 0", history);
  if (!(mog2_var_threshold > 0.0) || !std::isfinite(mog2_var_threshold))
    return Fail(error, "mog2_var_threshold", "> 0", mog2_var_threshold);
  if (!(shadow_threshold > 0.0 && shadow_threshold < 1.0))
    return Fail(error, "shadow_threshold", "in (0, 1)", shadow_threshold);
  if (!(knn_dist2_threshold > 0.0) || !std::isfinite(knn_dist2_threshold))
    return Fail(error, "knn_dist2_threshold", "> 0", knn_dist2_threshold);
  if (warmup_frames < 0) return Fail(error, "warmup_frames", ">= 0", warmup_frames);
  if (!ValidRate(warmup_learning_rate))
    return Fail(error, "warmup_learning_rate", "-1 or in [0, 1]", warmup_learning_rate);
  if (!ValidRate(learning_rate)) return Fail(error, "learning_rate", "-1 or in [0, 1]", learning_rate);
  if (background_height_px != 0 && background_height_px < 60)
    return Fail(error, "background_height_px", "0 (the working size) or >= 60", background_height_px);
  if (clip_background_frames < 3 || clip_background_frames > 200)
    return Fail(error, "clip_background_frames", "in [3, 200]", clip_background_frames);
  if (!(clip_background_clean_threshold > 0.0 && clip_background_clean_threshold <= 255.0))
    return Fail(error, "clip_background_clean_threshold", "in (0, 255]", clip_background_clean_threshold);
  if (ghost_check_interval < 1) return Fail(error, "ghost_check_interval", ">= 1", ghost_check_interval);
  if (ghost_confirm_checks < 1) return Fail(error, "ghost_confirm_checks", ">= 1", ghost_confirm_checks);
  if (foreground_threshold < 1 || foreground_threshold > 255)
    return Fail(error, "foreground_threshold", "in [1, 255]", foreground_threshold);
  if (open_kernel_px < 0) return Fail(error, "open_kernel_px", ">= 0", open_kernel_px);
  if (close_kernel_px < 0) return Fail(error, "close_kernel_px", ">= 0", close_kernel_px);
  if (!(min_blob_area_px > 0.0) || !std::isfinite(min_blob_area_px))
    return Fail(error, "min_blob_area_px", "> 0", min_blob_area_px);
  if (!(several_blobs_min_fraction > 0.0 && several_blobs_min_fraction <= 1.0))
    return Fail(error, "several_blobs_min_fraction", "in (0, 1]", several_blobs_min_fraction);
  return true;
}

cv::Rect WorkingScale::ToFrame(const cv::Rect& box, cv::Size frame) const {
  if (IsIdentity()) return box;
  const int x0 = static_cast<int>(std::floor(box.x * x)), y0 = static_cast<int>(std::floor(box.y * y));
  const int x1 = static_cast<int>(std::ceil(box.br().x * x)), y1 = static_cast<int>(std::ceil(box.br().y * y));
  return cv::Rect(cv::Point(x0, y0), cv::Point(x1, y1)) & cv::Rect(cv::Point(0, 0), frame);
}

cv::Size WorkingSize(cv::Size frame, int working_height_px) {
  if (working_height_px < 0)
    throw std::invalid_argument("WorkingSize: working_height_px must be >= 0 (got " +
                                std::to_string(working_height_px) + ")");
  if (working_height_px == 0 || frame.height <= working_height_px) return frame;
  const double width = static_cast<double>(frame.width) * working_height_px / frame.height;
  return {std::max(1, static_cast<int>(std::lround(width))), working_height_px};
}

WorkingScale ScaleOf(cv::Size frame, cv::Size working) {
  if (frame == working) return {};
  return {static_cast<double>(frame.width) / working.width, static_cast<double>(frame.height) / working.height};
}

cv::Mat ScaleDown(const cv::Mat& image, cv::Size size) {
  if (size.width <= 0 || size.height <= 0 || size.width > image.cols || size.height > image.rows)
    throw std::invalid_argument("ScaleDown: the size must be within the image's");
  if (size == image.size()) return image;
  cv::Mat out;
  const int k = std::min(image.cols / size.width, image.rows / size.height);
  if (k < 2 || (image.cols == k * size.width && image.rows == k * size.height)) {
    // A whole factor on both axes is OpenCV's fast path of INTER_AREA; below
    // 2, INTER_LINEAR already reads every pixel.
    cv::resize(image, out, size, 0.0, 0.0, k < 2 ? cv::INTER_LINEAR : cv::INTER_AREA);
    return out;
  }
  cv::Mat area;
  cv::resize(image, area, cv::Size(image.cols / k, image.rows / k), 0.0, 0.0, cv::INTER_AREA);
  cv::resize(area, out, size, 0.0, 0.0, cv::INTER_LINEAR);
  return out;
}

SegmentationOptions InWorkingPixels(const SegmentationOptions& options, const WorkingScale& scale) {
  if (scale.IsIdentity()) return options;
  SegmentationOptions o = options;
  o.min_blob_area_px = options.min_blob_area_px / (scale.x * scale.y);
  // Odd kernels keep the elliptic element centred on its anchor, so the
  // cleaning does not shift the silhouette by half a pixel.
  const auto kernel = [&](int frame_px) {
    if (frame_px == 0) return 0;
    const double working_px = frame_px / scale.y;
    return std::max(1, 2 * static_cast<int>(std::lround((working_px - 1.0) / 2.0)) + 1);
  };
  o.open_kernel_px = kernel(options.open_kernel_px);
  o.close_kernel_px = kernel(options.close_kernel_px);
  return o;
}

cv::Mat MaskToBinary(const cv::Mat& mask) {
  if (mask.empty()) throw std::invalid_argument("MaskToBinary: empty mask");
  if (mask.channels() > 4)
    throw std::invalid_argument("MaskToBinary: expected 1 to 4 channels (got " + std::to_string(mask.channels()) +
                                ")");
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

cv::Mat CleanForeground(const cv::Mat& raw_mask, const SegmentationOptions& options) {
  cv::Mat fg;
  cv::threshold(raw_mask, fg, options.foreground_threshold - 1, 255, cv::THRESH_BINARY);
  if (options.open_kernel_px > 0) {
    const cv::Size k(options.open_kernel_px, options.open_kernel_px);
    cv::morphologyEx(fg, fg, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, k));
  }
  if (options.close_kernel_px > 0) {
    const cv::Size k(options.close_kernel_px, options.close_kernel_px);
    cv::morphologyEx(fg, fg, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, k));
  }
  return fg;
}

std::vector<Blob> FindBlobs(const cv::Mat& fg, const SegmentationOptions& options, cv::Mat* kept_foreground) {
  if (fg.type() != CV_8UC1) throw std::invalid_argument("FindBlobs: expected a CV_8UC1 foreground mask");
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(fg, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<Blob> blobs;
  for (std::vector<cv::Point>& contour : contours) {
    const double area = cv::contourArea(contour);
    if (area < options.min_blob_area_px) continue;
    const cv::Moments m = cv::moments(contour);
    if (!(m.m00 > 0.0)) continue;
    Blob blob;
    blob.area_px = area;
    blob.box = cv::boundingRect(contour);
    blob.centroid_px = cv::Point2d(m.m10 / m.m00, m.m01 / m.m00);
    blob.contour = std::move(contour);
    blobs.push_back(std::move(blob));
  }
  if (kept_foreground != nullptr) {
    *kept_foreground = cv::Mat::zeros(fg.size(), CV_8UC1);
    for (const Blob& blob : blobs)
      cv::drawContours(*kept_foreground, std::vector<std::vector<cv::Point>>{blob.contour}, 0, cv::Scalar(255),
                       cv::FILLED);
    if (!options.fill_holes) *kept_foreground &= fg;
  }
  return blobs;
}

DetectorReport ReportForBlob(const cv::Mat& fg, std::vector<Blob> blobs, int chosen, const cv::Mat& kept_foreground,
                             const SegmentationOptions& options) {
  if (chosen < -1 || chosen >= static_cast<int>(blobs.size()))
    throw std::invalid_argument("ReportForBlob: chosen blob out of range");
  DetectorReport report;
  report.num_blobs = static_cast<int>(blobs.size());
  report.foreground = kept_foreground;
  if (chosen < 0) {
    report.status = DetectionStatus::kNoPerson;
    return report;
  }
  Blob& blob = blobs[static_cast<size_t>(chosen)];
  double other_area = 0.0;
  for (int i = 0; i < static_cast<int>(blobs.size()); ++i) {
    if (i != chosen) other_area = std::max(other_area, blobs[static_cast<size_t>(i)].area_px);
  }
  report.status = other_area >= options.several_blobs_min_fraction * blob.area_px ? DetectionStatus::kSeveralBlobs
                                                                                  : DetectionStatus::kOk;
  report.blob_area_px = blob.area_px;
  report.blob_box = blob.box;
  report.centroid_px = blob.centroid_px;
  report.silhouette = cv::Mat::zeros(fg.size(), CV_8UC1);
  cv::drawContours(report.silhouette, std::vector<std::vector<cv::Point>>{blob.contour}, 0, cv::Scalar(255),
                   cv::FILLED);
  if (!options.fill_holes) report.silhouette &= fg;
  report.contour = std::move(blob.contour);
  return report;
}

DetectorReport SelectPersonBlob(const cv::Mat& fg, const SegmentationOptions& options) {
  if (fg.type() != CV_8UC1) throw std::invalid_argument("SelectPersonBlob: expected a CV_8UC1 foreground mask");
  cv::Mat kept;
  std::vector<Blob> blobs = FindBlobs(fg, options, &kept);
  int largest = -1;
  for (int i = 0; i < static_cast<int>(blobs.size()); ++i) {
    if (largest < 0 || blobs[static_cast<size_t>(i)].area_px > blobs[static_cast<size_t>(largest)].area_px) largest = i;
  }
  return ReportForBlob(fg, std::move(blobs), largest, kept, options);
}

DetectorReport SegmentForeground(const cv::Mat& raw_mask, const SegmentationOptions& options) {
  return SelectPersonBlob(CleanForeground(raw_mask, options), options);
}

cv::Mat MatchExposure(const cv::Mat& bgr, const cv::Mat& reference_bgr) {
  if (bgr.type() != CV_8UC3 || reference_bgr.type() != CV_8UC3 || bgr.size() != reference_bgr.size() || bgr.empty())
    throw std::invalid_argument("MatchExposure: expected two CV_8UC3 images of one size");
  // Camera tone curves make the change depend on the intensity (a white wall
  // +8 %, a dark floor +40 %), so a gain is not enough: per channel, the
  // median frame value of the pixels whose background value falls in each of
  // 32 bins gives a monotone brightness transfer function, inverted into a
  // LUT. A person covers a minority of each bin's pixels; the median ignores them.
  constexpr int kBins = 32;
  constexpr int kMinSamples = 12;
  const int step = std::max(1, std::min(bgr.cols, bgr.rows) / 96);
  // Per channel and bin, a histogram of the frame's values (a median without
  // storing or sorting the samples) and the sum of the background's.
  std::vector<std::array<int, 256>> frame_hist(3 * kBins);
  for (auto& h : frame_hist) h.fill(0);
  std::array<std::array<int, kBins>, 3> bin_count{};
  std::array<std::array<int64_t, kBins>, 3> reference_sum{};
  for (int y = step / 2; y < bgr.rows; y += step) {
    const cv::Vec3b* f = bgr.ptr<cv::Vec3b>(y);
    const cv::Vec3b* r = reference_bgr.ptr<cv::Vec3b>(y);
    for (int x = step / 2; x < bgr.cols; x += step) {
      for (int c = 0; c < 3; ++c) {
        const int bin = r[x][c] * kBins / 256;
        ++frame_hist[static_cast<size_t>(c * kBins + bin)][f[x][c]];
        ++bin_count[c][bin];
        reference_sum[c][bin] += r[x][c];
      }
    }
  }
  cv::Mat lut(1, 256, CV_8UC3);
  for (int c = 0; c < 3; ++c) {
    // Bins in order of the background value with their frame median and
    // pixel count; the transfer function runs through the increasing run of
    // bins of the largest total count (a weighted longest increasing
    // subsequence). Dropping each bin that broke the order instead let one
    // small bin rule the rest: dark clothes of a person in the background (a
    // clip's median with someone who stood still) took the frame's white wall
    // as their median, and every darker bin after it was dropped (the red
    // channel of a real clip went from 126 to 44).
    std::vector<double> medians, references, counts;
    for (int b = 0; b < kBins; ++b) {
      const int count = bin_count[c][b];
      if (count < kMinSamples) continue;
      // The value of rank count / 2 (from 0) in increasing order.
      const std::array<int, 256>& h = frame_hist[static_cast<size_t>(c * kBins + b)];
      int value = 0;
      for (int below = h[0]; below <= count / 2; below += h[++value]) {
      }
      medians.push_back(value);
      references.push_back(static_cast<double>(reference_sum[c][b]) / count);
      counts.push_back(static_cast<double>(count));
    }
    const size_t n = medians.size();
    std::vector<double> best(n);
    std::vector<int> previous(n, -1);
    for (size_t i = 0; i < n; ++i) {
      best[i] = counts[i];
      for (size_t j = 0; j < i; ++j) {
        if (medians[j] < medians[i] && best[j] + counts[i] > best[i]) {
          best[i] = best[j] + counts[i];
          previous[i] = static_cast<int>(j);
        }
      }
    }
    std::vector<double> from, to;  // frame value -> background value
    if (n > 0) {
      int i = static_cast<int>(std::max_element(best.begin(), best.end()) - best.begin());
      for (; i >= 0; i = previous[static_cast<size_t>(i)]) {
        from.push_back(medians[static_cast<size_t>(i)]);
        to.push_back(references[static_cast<size_t>(i)]);
      }
      std::reverse(from.begin(), from.end());
      std::reverse(to.begin(), to.end());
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

// ---------------------------------------------------------------------------

BackgroundModel::BackgroundModel(const SegmentationOptions& options) : options_(options) { ThrowIfInvalid(options_); }
BackgroundModel::~BackgroundModel() = default;
BackgroundModel::BackgroundModel(BackgroundModel&&) noexcept = default;
BackgroundModel& BackgroundModel::operator=(BackgroundModel&&) noexcept = default;

void BackgroundModel::Reset() {
  model_.reset();
  model_size_ = cv::Size();
  frames_learned_ = 0;
  background_image_.release();
  background_edges_.release();
  frames_since_background_ = 0;
  samples_.clear();
  recent_.clear();
  seeded_ = false;
  frames_since_sample_ = 0;
  ghost_votes_.release();
  frames_since_ghost_check_ = 0;
  ghost_repairs_ = 0;
}

bool BackgroundModel::IsWarmedUp() const { return model_ && frames_learned_ >= options_.warmup_frames; }

bool BackgroundModel::EnsureModel(const cv::Mat& bgr) {
  if (model_ && bgr.size() == model_size_) return false;
  Reset();
  if (options_.background_method == BackgroundMethod::kMog2) {
    auto mog2 = cv::createBackgroundSubtractorMOG2(options_.history, options_.mog2_var_threshold,
                                                   options_.detect_shadows);
    mog2->setShadowThreshold(options_.shadow_threshold);
    model_ = mog2;
  } else {
    auto knn = cv::createBackgroundSubtractorKNN(options_.history, options_.knn_dist2_threshold,
                                                 options_.detect_shadows);
    knn->setShadowThreshold(options_.shadow_threshold);
    model_ = knn;
  }
  model_size_ = bgr.size();
  return true;
}

cv::Mat BackgroundModel::ToModelSize(const cv::Mat& bgr) const {
  const cv::Size size = WorkingSize(bgr.size(), options_.background_height_px);
  if (size == bgr.size()) return bgr;
  cv::Mat small;
  cv::resize(bgr, small, size, 0.0, 0.0, cv::INTER_AREA);
  return small;
}

bool BackgroundModel::Learn(const cv::Mat& image, double learning_rate) {
  if (image.empty()) throw std::invalid_argument("BackgroundModel::Learn: empty image");
  if (!ValidRate(learning_rate))
    throw std::invalid_argument("BackgroundModel::Learn: learning_rate must be -1 or in [0, 1] (got " +
                                FormatNumber(learning_rate) + ")");
  const cv::Mat bgr = ToBgr8(image);
  const bool restarted = EnsureModel(bgr);
  cv::Mat unused;
  model_->apply(ToModelSize(bgr), unused, learning_rate);
  ++frames_learned_;
  return restarted;
}

void BackgroundModel::Seed(const cv::Mat& plate, const std::vector<cv::Mat>& samples) {
  if (plate.empty()) throw std::invalid_argument("BackgroundModel::Seed: empty plate");
  const cv::Mat plate_bgr = ToBgr8(plate);
  std::vector<cv::Mat> model_samples;
  for (const cv::Mat& sample : samples) {
    const cv::Mat bgr = ToBgr8(sample);
    if (bgr.size() != plate_bgr.size())
      throw std::invalid_argument("BackgroundModel::Seed: a sample of another size than the plate");
    // Cleaned at the size they come in, where a person's rim is sharpest.
    model_samples.push_back(ToModelSize(CleanSample(bgr, plate_bgr)).clone());
  }
  Reset();
  EnsureModel(plate_bgr);
  samples_ = std::move(model_samples);
  seeded_ = true;
  Train(ToModelSize(plate_bgr), false, cv::Mat());
  frames_learned_ = std::max(frames_learned_, options_.warmup_frames);
}

cv::Mat BackgroundModel::CleanSample(const cv::Mat& sample, const cv::Mat& plate) const {
  cv::Mat diff;
  cv::absdiff(sample, plate, diff);
  std::vector<cv::Mat> planes;
  cv::split(diff, planes);
  cv::Mat largest = cv::max(cv::max(planes[0], planes[1]), planes[2]);
  cv::Mat moving;
  cv::compare(largest, options_.clip_background_clean_threshold, moving, cv::CMP_GT);
  cv::Mat cleaned = sample.clone();
  plate.copyTo(cleaned, WidenRim(moving));
  return cleaned;
}

void BackgroundModel::Train(const cv::Mat& plate, bool clean_samples, const cv::Mat& repaired) {
  cv::Mat unused;
  // Learning rate 1 makes the plate the model's one mode; the samples then
  // give each pixel the spread of the scene's noise and compression (a model
  // of the plate alone has MOG2's initial variance everywhere and flickers).
  model_->apply(plate, unused, 1.0);
  int learned = 1;
  for (size_t k = 0; k < samples_.size(); ++k) {
    ++learned;
    cv::Mat sample = clean_samples ? CleanSample(samples_[k], plate) : samples_[k];
    // The samples never saw the scene where the ghost was: the frames since
    // it was first found did, with its noise.
    if (!repaired.empty() && !recent_.empty()) {
      if (sample.data == samples_[k].data) sample = sample.clone();
      recent_[k % recent_.size()].copyTo(sample, repaired);
    }
    model_->apply(sample, unused, 1.0 / learned);
  }
  frames_learned_ += learned;
  background_image_.release();
  background_edges_.release();
  frames_since_background_ = 0;
  ghost_votes_.release();
  frames_since_ghost_check_ = 0;
}

const cv::Mat& BackgroundModel::BackgroundImage(cv::Size size) {
  // Refreshed now and then, so that it follows the slow changes the model
  // learns (learning_rate), but not every frame: it is a pass over the model.
  constexpr int kRefreshFrames = 100;
  if (background_image_.empty() || frames_since_background_ >= kRefreshFrames) {
    cv::Mat background;
    model_->getBackgroundImage(background);
    if (background.size() == size && background.type() == CV_8UC3) {
      background_image_ = background;
      background_edges_.release();
    }
    frames_since_background_ = 0;
  }
  return background_image_;
}

BackgroundResult BackgroundModel::Apply(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("BackgroundModel::Apply: empty image");
  const cv::Mat bgr = ToBgr8(image);
  BackgroundResult result;
  result.restarted = EnsureModel(bgr);
  cv::Mat raw;
  const cv::Mat model_bgr = ToModelSize(bgr);
  if (frames_learned_ < options_.warmup_frames) {
    model_->apply(model_bgr, raw, options_.warmup_learning_rate);
    ++frames_learned_;
    result.warming_up = true;
    return result;
  }
  const cv::Mat matched = options_.compensate_exposure ? CompensateExposure(model_bgr) : model_bgr;
  model_->apply(matched, raw, options_.learning_rate);
  if (options_.repair_ghosts) {
    // A model that warmed up on the first frames (a camera) keeps a frame
    // now and then as its samples of the scene's noise for a repair (Train),
    // with what it finds foreground or shadow replaced by its background. A
    // seeded model keeps the clip's samples: frames of the run would teach it
    // the parts of a person too like the background to be found, where they
    // stood for a while.
    constexpr int kSampleEvery = 25;
    constexpr size_t kMaxSamples = 25;
    if (!seeded_ && ++frames_since_sample_ >= kSampleEvery) {
      frames_since_sample_ = 0;
      const cv::Mat& background = BackgroundImage(matched.size());
      if (!background.empty()) {
        cv::Mat sample = matched.clone();
        background.copyTo(sample, WidenRim(raw > 0));
        if (samples_.size() >= kMaxSamples) samples_.erase(samples_.begin());
        samples_.push_back(sample);
      }
    }
    // The last frames, which show the scene where a ghost is repaired (Train).
    const size_t keep = static_cast<size_t>(std::min(30, options_.ghost_check_interval * options_.ghost_confirm_checks));
    while (recent_.size() > keep) recent_.erase(recent_.begin());
    cv::Mat slot;  // the oldest frame's buffer, reused
    if (recent_.size() == keep) {
      slot = recent_.front();
      recent_.erase(recent_.begin());
    }
    matched.copyTo(slot);
    recent_.push_back(slot);
  }
  // The check runs with the repair off too, so that a ghost is reported, at
  // half the rate: then it only warns.
  const int interval = options_.ghost_check_interval * (options_.repair_ghosts ? 1 : 2);
  if (frames_since_ghost_check_++ % interval == 0)
    result.ghost_repaired = CheckGhosts(matched, raw, &result.ghost_found);
  // Until the next check, what it found a ghost is not foreground.
  if ((options_.repair_ghosts || options_.mask_ghosts) && !ghost_votes_.empty()) raw.setTo(0, ghost_votes_ > 0);
  ++frames_since_background_;
  if (raw.size() != bgr.size()) cv::resize(raw, raw, bgr.size(), 0.0, 0.0, cv::INTER_NEAREST);
  result.raw_mask = raw;
  return result;
}

bool BackgroundModel::CheckGhosts(const cv::Mat& frame, cv::Mat& raw, bool* found) {
  *found = false;
  // The background's edges go with its image (BackgroundImage).
  const cv::Mat& background = BackgroundImage(frame.size());
  if (background.empty()) return false;
  if (background_edges_.empty()) background_edges_ = EdgeStrength(background);
  // The regions: the foreground without specks, its fragments joined a little.
  cv::Mat foreground;
  cv::compare(raw, options_.foreground_threshold, foreground, cv::CMP_GE);
  cv::morphologyEx(foreground, foreground, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
  cv::morphologyEx(foreground, foreground, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  const Regions regions = ConnectedRegions(foreground);
  const int n = static_cast<int>(regions.area.size());
  if (ghost_votes_.size() != frame.size()) ghost_votes_ = cv::Mat::zeros(frame.size(), CV_8UC1);
  cv::Mat ghosts = cv::Mat::zeros(frame.size(), CV_8UC1);
  cv::Mat repair = cv::Mat::zeros(frame.size(), CV_8UC1);
  bool any_repair = false;
  // Regions under 1/2000 of the image are specks, not worth a repair.
  const double min_area = std::max(20.0, 5e-4 * static_cast<double>(frame.total()));
  const cv::Rect image(0, 0, frame.cols, frame.rows);
  for (int i = 1; i < n; ++i) {
    if (regions.area[i] < min_area) continue;
    // The region's box with a pixel round it, so that its outline is inside;
    // the frame's edges in it from two pixels more, as over the whole frame.
    const cv::Rect& component = regions.box[i];
    const cv::Rect box = (component + cv::Size(2, 2) - cv::Point(1, 1)) & image;
    const cv::Rect context = (component + cv::Size(6, 6) - cv::Point(3, 3)) & image;
    const cv::Mat frame_edges = EdgeStrength(frame(context))(box - context.tl());
    const cv::Mat region = regions.labels(box) == i;
    if (!CompareOutlineEdges(region, frame_edges, background_edges_(box)).IsGhost()) continue;
    ghosts(box).setTo(255, region);
    // A region already found a ghost at the last checks, one vote each.
    const double votes = cv::mean(ghost_votes_(box), region)[0];
    if (votes + 1.0 >= options_.ghost_confirm_checks - 0.5) {
      repair(box).setTo(255, region);
      any_repair = true;
    }
  }
  cv::add(ghost_votes_, 1, ghost_votes_, ghosts);
  ghost_votes_.setTo(0, ghosts == 0);
  *found = any_repair;
  if (!any_repair || !options_.repair_ghosts) return false;
  // Its rim too, as a person's in Seed.
  repair = WidenRim(repair);
  cv::Mat plate = background.clone();
  frame.copyTo(plate, repair);
  raw.setTo(0, repair);
  ++ghost_repairs_;
  Train(plate, true, repair);
  return true;
}

Regions ConnectedRegions(const cv::Mat& binary) {
  if (binary.empty() || binary.type() != CV_8UC1)
    throw std::invalid_argument("ConnectedRegions: the image must be a non-empty CV_8UC1");
  Regions regions;
  const int n = cv::connectedComponents(binary, regions.labels, 8, CV_32S);
  regions.area.assign(static_cast<size_t>(n), 0);
  std::vector<int> x0(n, binary.cols), y0(n, binary.rows), x1(n, -1), y1(n, -1);
  for (int y = 0; y < binary.rows; ++y) {
    const int* row = regions.labels.ptr<int>(y);
    for (int x = 0; x < binary.cols; ++x) {
      const int l = row[x];
      ++regions.area[l];
      x0[l] = std::min(x0[l], x);
      x1[l] = std::max(x1[l], x);
      y0[l] = std::min(y0[l], y);
      y1[l] = std::max(y1[l], y);
    }
  }
  regions.box.resize(static_cast<size_t>(n));
  for (int l = 0; l < n; ++l)
    if (regions.area[l] > 0) regions.box[l] = cv::Rect(x0[l], y0[l], x1[l] - x0[l] + 1, y1[l] - y0[l] + 1);
  return regions;
}

cv::Mat EdgeStrength(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("EdgeStrength: empty image");
  cv::Mat grey;
  cv::cvtColor(ToBgr8(image), grey, cv::COLOR_BGR2GRAY);
  cv::Mat dx, dy, magnitude;
  cv::Sobel(grey, dx, CV_32F, 1, 0, 3);
  cv::Sobel(grey, dy, CV_32F, 0, 1, 3);
  cv::magnitude(dx, dy, magnitude);
  cv::dilate(magnitude, magnitude, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  return magnitude;
}

bool OutlineEdges::IsGhost() const {
  return boundary_px > 0 && background_only_px >= 0.4 * boundary_px && frame_px <= 0.25 * boundary_px;
}

OutlineEdges CompareOutlineEdges(const cv::Mat& region, const cv::Mat& frame_edges, const cv::Mat& background_edges) {
  if (region.type() != CV_8UC1 || frame_edges.type() != CV_32FC1 || background_edges.type() != CV_32FC1)
    throw std::invalid_argument("CompareOutlineEdges: a CV_8UC1 region and CV_32FC1 edge strengths");
  if (region.size() != frame_edges.size() || region.size() != background_edges.size())
    throw std::invalid_argument("CompareOutlineEdges: the region and the edge strengths differ in size");
  constexpr float kEdge = 32.0f;
  cv::Mat inside = region != 0;
  cv::Mat eroded;
  cv::erode(inside, eroded, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)), cv::Point(-1, -1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  OutlineEdges out;
  for (int y = 0; y < region.rows; ++y) {
    const uchar* in = inside.ptr<uchar>(y);
    const uchar* er = eroded.ptr<uchar>(y);
    const float* f = frame_edges.ptr<float>(y);
    const float* b = background_edges.ptr<float>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (!in[x] || er[x]) continue;
      ++out.boundary_px;
      if (f[x] >= kEdge && f[x] >= 0.5f * b[x]) {
        ++out.frame_px;
      } else if (b[x] >= kEdge) {
        ++out.background_only_px;
      }
    }
  }
  return out;
}

cv::Mat BackgroundModel::CompensateExposure(const cv::Mat& bgr) {
  // The reference is the model's background image (BackgroundImage).
  const cv::Mat& reference = BackgroundImage(bgr.size());
  if (reference.empty()) return bgr;
  return MatchExposure(bgr, reference);
}

}  // namespace hgpt::vision
