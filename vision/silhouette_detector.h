#pragma once
// The silhouette detector of docs/design.md 6: the frame scaled down to a
// bounded working size (docs/detector.md: Working size) -> background
// subtraction (MOG2 or KNN) -> cleaned silhouette -> largest person blob -> star skeleton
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
  // A frame taller than this many rows is scaled down to it (ScaleDown,
  // aspect kept) before the background model, and everything
  // after runs at that working size; the outputs are mapped back to frame
  // pixels and the pixel options (min_blob_area_px, the kernels, the target
  // point, the background plate) stay in frame pixels (docs/detector.md:
  // Working size). A frame at most this tall is not scaled. 0: every frame at
  // its full size; else >= 120 (480: the size the defaults were measured at).
  int working_height_px = 480;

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
  // background. A mask taller than working_height_px is scaled down like a
  // frame (foreground where the scaled mask is at least half on). Throws
  // std::invalid_argument for an empty mask.
  Detection DetectInMask(const cv::Mat& mask, uint64_t frame_index = 0, int64_t time_ns = 0);

  // Trains the background on a frame known to show the empty scene
  // (learning_rate -1: automatic). Counts towards the warm-up.
  void LearnBackground(const cv::Mat& image, double learning_rate = -1.0);

  // Starts the background model from a known background (a clean plate, or
  // a clip's mode) and `samples` of the scene (BackgroundModel::Seed): no
  // warm-up follows. Forgets the label history. The plate and the samples
  // (of the plate's size) are at the frame's size, scaled down here, or
  // already at its working size (ToWorkingSize). Throws
  // std::invalid_argument for an empty plate or a sample of another size.
  void SeedBackground(const cv::Mat& plate, const std::vector<cv::Mat>& samples = {});

  // `image` as the detector works on it: ScaleDown to
  // WorkingSize(image.size(), working_height_px), or `image` itself (not
  // copied) when that is its size.
  cv::Mat ToWorkingSize(const cv::Mat& image) const;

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
  // Segmentation, star skeleton and labelling of a raw foreground mask at
  // the working size, then every output in frame pixels of `frame_size`
  // (the working image scaled by `scale`). `bgr` (may be empty) is the
  // working image; it gives the target tracker its colours.
  Detection FromMask(const cv::Mat& raw_mask, const cv::Mat& bgr, const WorkingScale& scale, cv::Size frame_size,
                     uint64_t frame_index, int64_t time_ns);
  // The same in working pixels.
  Detection FromMaskAtWorkingSize(const cv::Mat& raw_mask, const cv::Mat& bgr, const WorkingScale& scale,
                                  uint64_t frame_index, int64_t time_ns);
  // Restarts the background model when a frame of another size than the
  // previous ones comes (two sizes may share a working size).
  void NoteFrameSize(cv::Size frame_size);

  DetectorOptions options_;
  cv::Size frame_size_;  // of the frames seen since the model started; empty: not known yet
  BackgroundModel background_;
  ExtremityLabeller labeller_;
  TargetTracker target_;
};

// A SilhouetteDetector behind the interface (the pipeline's and the GUI's
// form). Throws OptionsError when options.Check() fails.
std::unique_ptr<Detector> MakeSilhouetteDetector(const DetectorOptions& options = {});

}  // namespace hgpt::vision
