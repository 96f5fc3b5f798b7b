#include "vision/silhouette_detector.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

#include "core/common/check_option.h"
#include "core/common/error.h"

namespace hgpt::vision {
namespace {

// The options, once they passed Check(): the parts are built from checked options.
const DetectorOptions& Checked(const DetectorOptions& options) {
  ThrowIfInvalid(options);
  return options;
}

// Below 120 rows a person is a few dozen pixels tall: the star skeleton's
// peaks and the one-pixel kernels no longer resolve hands and feet.
constexpr int kMinWorkingHeightPx = 120;

bool HasBlob(DetectionStatus status) {
  return status == DetectionStatus::kOk || status == DetectionStatus::kSeveralBlobs ||
         status == DetectionStatus::kTargetMerged;
}

// Every output of a detection made at the working size in frame pixels
// (docs/detector.md: Working size); the masks stay at the working size.
void MapToFrame(const WorkingScale& scale, cv::Size frame_size, Detection* d) {
  if (scale.IsIdentity()) return;
  DetectorReport& r = d->report;
  r.mask_scale = cv::Point2d(scale.x, scale.y);
  if (HasBlob(r.status)) {
    r.blob_area_px = scale.AreaToFrame(r.blob_area_px);
    r.blob_box = scale.ToFrame(r.blob_box, frame_size);
    r.centroid_px = scale.ToFrame(r.centroid_px);
  }
  for (cv::Point& p : r.contour) {
    const cv::Point2d f = scale.ToFrame(cv::Point2d(p));
    p = cv::Point(static_cast<int>(std::lround(f.x)), static_cast<int>(std::lround(f.y)));
  }
  // Prominences are lengths along the distance signal: the geometric mean of
  // the two scales (they differ only by the rounding of the working width).
  const double length_scale = std::sqrt(scale.x * scale.y);
  for (StarPeak& p : r.peaks) {
    p.point_px = scale.ToFrame(p.point_px);
    p.distance_px = cv::norm(p.point_px - r.centroid_px);
    p.prominence_px *= length_scale;
  }
  FrameObservation& o = d->observation;
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    if (!o.visible[j]) continue;  // (0, 0) when not visible (core/tracking/observation.h)
    const cv::Point2d f = scale.ToFrame(cv::Point2d(o.points_px[j].x(), o.points_px[j].y()));
    o.points_px[j] = Vec2(f.x, f.y);
  }
}

}  // namespace

bool DetectorOptions::Check(std::string* error) const {
  if (working_height_px != 0 && working_height_px < kMinWorkingHeightPx)
    return FailField(error, "working_height_px", "0 (full size) or >= 120", working_height_px);
  if (!SegmentationOptions::Check(error)) return false;
  if (!TargetOptions::Check(error)) return false;
  if (!StarSkeletonOptions::Check(error)) return false;
  return LabellingOptions::Check(error);
}

// ---------------------------------------------------------------------------

SilhouetteDetector::SilhouetteDetector(const DetectorOptions& options)
    : options_(Checked(options)), background_(options_), labeller_(options_), target_(options_) {}
SilhouetteDetector::~SilhouetteDetector() = default;
SilhouetteDetector::SilhouetteDetector(SilhouetteDetector&&) noexcept = default;
SilhouetteDetector& SilhouetteDetector::operator=(SilhouetteDetector&&) noexcept = default;

void SilhouetteDetector::Reset() {
  frame_size_ = cv::Size();
  background_.Reset();
  labeller_.Reset();
  target_.Reset();
}

bool SilhouetteDetector::IsWarmedUp() const { return background_.IsWarmedUp(); }

std::string SilhouetteDetector::Name() const { return "silhouette"; }

cv::Mat SilhouetteDetector::ToWorkingSize(const cv::Mat& image) const {
  return ScaleDown(image, WorkingSize(image.size(), options_.working_height_px));
}

void SilhouetteDetector::NoteFrameSize(cv::Size frame_size) {
  if (!frame_size_.empty() && frame_size != frame_size_) background_.Reset();
  frame_size_ = frame_size;
}

void SilhouetteDetector::LearnBackground(const cv::Mat& image, double learning_rate) {
  if (image.empty()) throw std::invalid_argument("BackgroundModel::Learn: empty image");
  const cv::Mat bgr = ToBgr8(image);
  NoteFrameSize(bgr.size());
  // A restarted model (first frame, new frame size) makes the label history stale.
  if (background_.Learn(ToWorkingSize(bgr), learning_rate)) {
    labeller_.Reset();
    target_.Reset();
  }
}

void SilhouetteDetector::SeedBackground(const cv::Mat& plate, const std::vector<cv::Mat>& samples) {
  if (plate.empty()) throw std::invalid_argument("BackgroundModel::Seed: empty plate");
  const cv::Mat plate_bgr = ToBgr8(plate);
  std::vector<cv::Mat> working_samples;
  working_samples.reserve(samples.size());
  for (const cv::Mat& sample : samples) {
    if (sample.size() != plate.size())
      throw std::invalid_argument("BackgroundModel::Seed: a sample of another size than the plate");
    working_samples.push_back(ToWorkingSize(ToBgr8(sample)));
  }
  const cv::Mat working_plate = ToWorkingSize(plate_bgr);
  background_.Seed(working_plate, working_samples);
  // A plate that was scaled down is at the frame's size; one at its working
  // size (ToWorkingSize) leaves the frame size to the first frame.
  frame_size_ = working_plate.size() != plate_bgr.size() ? plate_bgr.size() : cv::Size();
  labeller_.Reset();
  target_.Reset();
}

void SilhouetteDetector::LearnEmptyScene(const cv::Mat& image) { LearnBackground(image); }

Detection SilhouetteDetector::Detect(const cv::Mat& image, uint64_t frame_index, int64_t time_ns) {
  if (image.empty()) throw std::invalid_argument("SilhouetteDetector::Detect: empty image");
  const cv::Mat bgr = ToBgr8(image);
  NoteFrameSize(bgr.size());
  const cv::Mat working = ToWorkingSize(bgr);
  const BackgroundResult background = background_.Apply(working);
  if (background.restarted) {
    labeller_.Reset();
    target_.Reset();
  }
  if (background.warming_up) {
    Detection d;
    d.observation.frame_index = frame_index;
    d.observation.time_ns = time_ns;
    d.report.status = DetectionStatus::kWarmingUp;
    d.image = bgr;
    labeller_.SkipFrame();
    return d;
  }
  Detection d = FromMask(background.raw_mask, working, ScaleOf(bgr.size(), working.size()), bgr.size(), frame_index,
                         time_ns);
  d.report.ghost_found = background.ghost_found;
  d.report.background_repaired = background.ghost_repaired;
  d.image = bgr;
  return d;
}

Detection SilhouetteDetector::Process(VideoFrame frame) {
  if (frame.status != FrameStatus::kOk || frame.image.empty()) {
    Detection d;
    d.observation.frame_index = frame.frame_index;
    d.observation.time_ns = frame.time_ns;
    d.report.status = DetectionStatus::kDecodeFailure;
    labeller_.SkipFrame();
    target_.SkipFrame();
    return d;
  }
  return Detect(frame.image, frame.frame_index, frame.time_ns);
}

Detection SilhouetteDetector::DetectInMask(const cv::Mat& mask, uint64_t frame_index, int64_t time_ns) {
  const cv::Mat binary = MaskToBinary(mask);
  cv::Mat working = ToWorkingSize(binary);
  // A working pixel is foreground where the scaled mask is at least half on
  // (at a whole factor: where at least half of the pixels it covers are).
  if (working.size() != binary.size()) cv::threshold(working, working, 127, 255, cv::THRESH_BINARY);
  return FromMask(working, cv::Mat(), ScaleOf(binary.size(), working.size()), binary.size(), frame_index, time_ns);
}

Detection SilhouetteDetector::FromMask(const cv::Mat& raw_mask, const cv::Mat& bgr, const WorkingScale& scale,
                                       cv::Size frame_size, uint64_t frame_index, int64_t time_ns) {
  Detection det = FromMaskAtWorkingSize(raw_mask, bgr, scale, frame_index, time_ns);
  MapToFrame(scale, frame_size, &det);
  return det;
}

Detection SilhouetteDetector::FromMaskAtWorkingSize(const cv::Mat& raw_mask, const cv::Mat& bgr,
                                                    const WorkingScale& scale, uint64_t frame_index,
                                                    int64_t time_ns) {
  Detection det;
  det.observation.frame_index = frame_index;
  det.observation.time_ns = time_ns;
  // The pixel options are in frame pixels; the mask is in working pixels.
  const SegmentationOptions segmentation = InWorkingPixels(options_, scale);
  const cv::Mat fg = CleanForeground(raw_mask, segmentation);
  cv::Mat kept;
  std::vector<Blob> blobs = FindBlobs(fg, segmentation, &kept);
  int chosen = -1;
  int target_id = -1;
  std::string reason;
  if (options_.follow_target) {
    const TargetChoice choice = target_.Choose(bgr, blobs, scale);
    reason = choice.reason;
    target_id = choice.target_id;
    if (choice.merged) {
      // The blob holds someone else too: its star skeleton would give their
      // limbs. No points; the tracker predicts (docs/detector.md: One person, followed).
      det.report.status = DetectionStatus::kTargetMerged;
      det.report.num_blobs = static_cast<int>(blobs.size());
      det.report.foreground = kept;
      det.report.centroid_px = choice.position_px;
      det.report.blob_box = blobs[static_cast<size_t>(choice.blob)].box;
      det.report.target_reason = reason;
      det.report.target_id = target_id;
      labeller_.SkipFrame();
      return det;
    }
    chosen = choice.blob;
  } else {
    for (int i = 0; i < static_cast<int>(blobs.size()); ++i) {
      if (chosen < 0 || blobs[static_cast<size_t>(i)].area_px > blobs[static_cast<size_t>(chosen)].area_px) chosen = i;
    }
    reason = chosen >= 0 ? "the largest blob" : "no blob";
  }
  det.report = ReportForBlob(fg, std::move(blobs), chosen, kept, segmentation);
  det.report.target_reason = reason;
  det.report.target_id = target_id;
  if (det.report.status == DetectionStatus::kNoPerson) {
    labeller_.SkipFrame();
    return det;
  }
  det.report.peaks =
      StarSkeletonPeaks(det.report.contour, det.report.centroid_px, det.report.blob_box.height, options_);
  labeller_.Label(det.report, &det.observation);
  return det;
}

std::unique_ptr<Detector> MakeSilhouetteDetector(const DetectorOptions& options) {
  return std::make_unique<SilhouetteDetector>(options);
}

}  // namespace hgpt::vision
