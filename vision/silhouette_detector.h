#pragma once
// The silhouette detector of method.md 6: background subtraction (MOG2 or
// KNN) -> cleaned silhouette -> largest person blob -> star skeleton
// (Fujiyoshi & Lipton 1998: local maxima of the contour's distance from the
// centroid) -> head, hands and feet labelled with a confidence, and the
// pelvis from the silhouette; labels kept stable across frames by matching
// each point to its prediction from the previous frames.
//
// The three parts, each usable and tested alone: segmentation.h (background
// model, mask cleaning, person blob), star_skeleton.h (extremity candidates),
// labelling.h (which candidate is which, stable across frames; left/right).

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vision/detector.h"
#include "vision/labelling.h"
#include "vision/segmentation.h"
#include "vision/star_skeleton.h"
#include "vision/target_tracker.h"

namespace hgpt::vision {

// Every setting of the silhouette detector; one key each in the settings
// file's "detector" section. The fields live in the options of the three
// parts (segmentation.h, star_skeleton.h, labelling.h) so that each part
// takes its own slice and is tested alone, while the settings reader, the GUI
// and the tests keep writing options.history, options.max_jump, ...
struct DetectorOptions : SegmentationOptions, TargetOptions, StarSkeletonOptions, LabellingOptions {
  // False (with the field and value in *error unless error is null) when a
  // field is out of range: every part's Check(), in the order above.
  bool Check(std::string* error) const;
};

// The detector of this file: a BackgroundModel, then SegmentForeground,
// StarSkeletonPeaks and an ExtremityLabeller on each frame. One per video
// stream (it learns the background and keeps the label history).
class SilhouetteDetector : public Detector {
 public:
  // Throws OptionsError when options.Check() fails.
  explicit SilhouetteDetector(const DetectorOptions& options = {});
  ~SilhouetteDetector() override;
  SilhouetteDetector(SilhouetteDetector&&) noexcept;
  SilhouetteDetector& operator=(SilhouetteDetector&&) noexcept;

  // Background subtraction on one frame, then as DetectInMask. Any depth and
  // 1, 3 or 4 channels are accepted (see ToBgr8); throws std::invalid_argument
  // for an empty image. A frame of another size than the previous ones
  // restarts the background model (and its warm-up).
  Detection Detect(const cv::Mat& image, uint64_t frame_index = 0, int64_t time_ns = 0);

  // Pipeline stage: Detect() on a decoded frame; a frame that failed to
  // decode gives kDecodeFailure with no visible point.
  Detection Process(VideoFrame frame) override;

  // Skips background subtraction: `mask` is a foreground mask (non-zero =
  // person, any depth, 1-4 channels), e.g. from a renderer with a known
  // background. Throws std::invalid_argument for an empty mask.
  Detection DetectInMask(const cv::Mat& mask, uint64_t frame_index = 0, int64_t time_ns = 0);

  // Trains the background on a frame known to show the empty scene
  // (learning_rate -1: automatic). Counts towards the warm-up.
  void LearnBackground(const cv::Mat& image, double learning_rate = -1.0);

  // Starts the background model from a known background (a clean plate, or
  // a clip's median) and `samples` of the scene (BackgroundModel::Seed): no
  // warm-up follows. Forgets the label history.
  void SeedBackground(const cv::Mat& plate, const std::vector<cv::Mat>& samples = {});

  // LearnBackground(image) at the automatic learning rate.
  void LearnEmptyScene(const cv::Mat& image) override;

  // Forgets the background model, the warm-up count and the label history.
  void Reset() override;

  // True once warmup_frames frames have trained the background.
  bool IsWarmedUp() const override;

  // "silhouette".
  std::string Name() const override;

  // The options the detector was made with.
  const DetectorOptions& options() const { return options_; }

 private:
  // Segmentation, star skeleton and labelling of a raw foreground mask.
  // `bgr` (may be empty) gives the target tracker its colours.
  Detection FromMask(const cv::Mat& raw_mask, const cv::Mat& bgr, uint64_t frame_index, int64_t time_ns);

  DetectorOptions options_;
  BackgroundModel background_;
  ExtremityLabeller labeller_;
  TargetTracker target_;
};

// A SilhouetteDetector behind the interface (the pipeline's and the GUI's
// form). Throws OptionsError when options.Check() fails.
std::unique_ptr<Detector> MakeSilhouetteDetector(const DetectorOptions& options = {});

}  // namespace hgpt::vision
