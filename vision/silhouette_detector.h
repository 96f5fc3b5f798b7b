#pragma once
// The silhouette detector of method.md 6: background subtraction (MOG2 or
// KNN) -> cleaned silhouette -> largest person blob -> star skeleton
// (Fujiyoshi & Lipton 1998: local maxima of the contour's distance from the
// centroid) -> head, hands and feet labelled with a confidence, and the
// pelvis from the silhouette; labels kept stable across frames by matching
// each point to its prediction from the previous frames.
//
// Left/right: a silhouette cannot tell them apart. With no history, left_*
// is the point with the smaller image x (the body seen from behind); later
// frames keep each label on the point nearest its prediction. The tracker's
// likelihood is swap invariant, so a consistent labelling is what matters.

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vision/detector.h"
#include "vision/segmentation.h"
#include "vision/star_skeleton.h"

namespace hgpt::vision {

struct DetectorOptions : SegmentationOptions, StarSkeletonOptions {
  // --- Background subtraction and silhouette: SegmentationOptions ---
  // --- Star skeleton: contour_samples, smoothing_window, min_peak_prominence (StarSkeletonOptions) ---
  // A candidate this prominent (fraction of the blob height) gets confidence 1,
  // less prominent ones proportionally less (> 0).
  double full_confidence_prominence = 0.12;

  // --- Labelling (fractions of the blob height, measured from the centroid) ---
  // The head is the candidate above the centroid by at least this much ...
  double head_min_above_centroid = 0.15;
  // ... and within this horizontal distance of the body axis, nearest the
  // upward vertical.
  double head_max_axis_offset = 0.25;
  // ... and within this distance of the blob top (a lower candidate is a
  // shoulder or a table edge: the head is then not visible), in (0, 1).
  double head_max_below_top = 0.25;
  // Feet are the (up to two) lowest candidates at least this far below the centroid.
  double feet_min_below_centroid = 0.2;
  // Hands are the (up to two) most prominent remaining candidates at least
  // this far from the centroid.
  double hand_min_distance = 0.15;
  // ... and at least this far from the head point when the head was found
  // (a shoulder corner beside the head is a contour maximum too, and in front
  // and back views, where a hand hangs inside the silhouette, it used to win),
  // in [0, 1); 0 turns the rule off.
  double hand_min_distance_from_head = 0.25;
  // Pelvis height: this fraction of the way from the head top (or the blob
  // top when the head is not found) down to the blob bottom, in (0, 1); its x
  // is the middle of the silhouette's run of pixels on that row nearest the
  // centroid. (On rendered CMU subjects the root sits at 0.41-0.42 of the
  // head-top-to-sole height, measured against the renderer's truth.)
  double pelvis_height_fraction = 0.42;

  // --- Temporal association ---
  // A point farther than this (fraction of the blob height, relative to the
  // body centroid) from its prediction is not the same point: it is marked not
  // visible (> 0).
  double max_jump = 0.3;
  // A label unseen for more than this many frames forgets its history and is
  // assigned again by the geometric rule (>= 0).
  int max_track_gap_frames = 5;

  // False (with the field and value in *error unless error is null) when a field is out of range.
  bool Check(std::string* error) const;
};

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
  struct Track {
    bool active = false;
    cv::Point2d offset;    // position relative to the centroid, in blob heights
    cv::Point2d velocity;  // per frame, in blob heights
    int frames_unseen = 0;
  };

  Detection FromMask(const cv::Mat& raw_mask, uint64_t frame_index, int64_t time_ns);
  void LabelPoints(const DetectorReport& report, FrameObservation* observation);
  void AgeTracks();

  DetectorOptions options_;
  BackgroundModel background_;
  std::array<Track, kNumExtremities> tracks_{};
};

// A SilhouetteDetector behind the interface (the pipeline's and the GUI's
// form). Throws OptionsError when options.Check() fails.
std::unique_ptr<Detector> MakeSilhouetteDetector(const DetectorOptions& options = {});

}  // namespace hgpt::vision
