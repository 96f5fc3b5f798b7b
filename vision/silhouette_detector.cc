#include "vision/silhouette_detector.h"

#include <stdexcept>

#include "core/common/error.h"

namespace hgpt::vision {
namespace {

// The options, once they passed Check(): the parts are built from checked options.
const DetectorOptions& Checked(const DetectorOptions& options) {
  ThrowIfInvalid(options);
  return options;
}

}  // namespace

bool DetectorOptions::Check(std::string* error) const {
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
  background_.Reset();
  labeller_.Reset();
  target_.Reset();
}

bool SilhouetteDetector::IsWarmedUp() const { return background_.IsWarmedUp(); }

std::string SilhouetteDetector::Name() const { return "silhouette"; }

void SilhouetteDetector::LearnBackground(const cv::Mat& image, double learning_rate) {
  // A restarted model (first frame, new frame size) makes the label history stale.
  if (background_.Learn(image, learning_rate)) {
    labeller_.Reset();
    target_.Reset();
  }
}

void SilhouetteDetector::SeedBackground(const cv::Mat& plate, const std::vector<cv::Mat>& samples) {
  background_.Seed(plate, samples);
  labeller_.Reset();
  target_.Reset();
}

void SilhouetteDetector::LearnEmptyScene(const cv::Mat& image) { LearnBackground(image); }

Detection SilhouetteDetector::Detect(const cv::Mat& image, uint64_t frame_index, int64_t time_ns) {
  if (image.empty()) throw std::invalid_argument("SilhouetteDetector::Detect: empty image");
  const cv::Mat bgr = ToBgr8(image);
  const BackgroundResult background = background_.Apply(bgr);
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
  Detection d = FromMask(background.raw_mask, bgr, frame_index, time_ns);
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
  return FromMask(MaskToBinary(mask), cv::Mat(), frame_index, time_ns);
}

Detection SilhouetteDetector::FromMask(const cv::Mat& raw_mask, const cv::Mat& bgr, uint64_t frame_index,
                                       int64_t time_ns) {
  Detection det;
  det.observation.frame_index = frame_index;
  det.observation.time_ns = time_ns;
  const cv::Mat fg = CleanForeground(raw_mask, options_);
  cv::Mat kept;
  std::vector<Blob> blobs = FindBlobs(fg, options_, &kept);
  int chosen = -1;
  std::string reason;
  if (options_.follow_target) {
    const TargetChoice choice = target_.Choose(bgr, blobs);
    reason = choice.reason;
    if (choice.merged) {
      // The blob holds someone else too: its star skeleton would give their
      // limbs. No points; the tracker predicts (docs/detector.md: One person, followed).
      det.report.status = DetectionStatus::kTargetMerged;
      det.report.num_blobs = static_cast<int>(blobs.size());
      det.report.foreground = kept;
      det.report.centroid_px = choice.position_px;
      det.report.blob_box = blobs[static_cast<size_t>(choice.blob)].box;
      det.report.target_reason = reason;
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
  det.report = ReportForBlob(fg, std::move(blobs), chosen, kept, options_);
  det.report.target_reason = reason;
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
