#pragma once
// One person, followed (docs/detector.md: One person, followed): the blob of
// each frame that is the target, chosen by its predicted position (constant
// velocity), its size and its appearance (an HSV colour histogram), with a
// cost and a gate, instead of the largest blob. A second person who crosses
// in front of or behind the target merges with it (the target is then
// predicted, not measured) and splits off again (the histogram tells which
// part is the target).

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "vision/segmentation.h"

namespace hgpt::vision {

struct TargetOptions {
  // Follow one target over frames; false: the largest blob of each frame.
  bool follow_target = true;
  // The first target is the blob whose centroid is nearest this image point,
  // in pixels of the frame (not of the working image); a negative
  // coordinate: the largest blob.
  double target_x_px = -1.0;
  double target_y_px = -1.0;
  // A blob farther than this from the target's predicted position, in target
  // heights, is not the target, in (0, 5].
  double target_gate_heights = 0.5;
  // A blob more than this many times larger than the target, covering its
  // predicted position and where another blob was in the last frame, holds
  // the target merged with that person, > 1.
  // (1.25: a person hidden behind a larger one leaves a blob 1.5 times the
  // target's; the gait changes a person's area by 10-15 % from frame to frame.)
  double target_max_area_ratio = 1.25;
  // A blob whose HSV histogram is farther than this (Bhattacharyya distance)
  // from the target's is not the target, in (0, 1].
  double target_max_colour_distance = 0.6;
  // Weight of the colour distance in the cost, beside the distance from the
  // prediction (target heights) and 0.5 |log area ratio|, >= 0.
  double target_colour_weight = 2.0;
  // Frames the target may go unmatched (predicted only) before it is lost
  // and acquired afresh, >= 0.
  int target_max_missed_frames = 30;

  // False (with the field and value in *error unless error is null) when a field is out of range.
  bool Check(std::string* error) const;
};

// What the tracker made of one frame's blobs.
struct TargetChoice {
  int blob = -1;             // index in the frame's blobs; -1: no blob is the target
  bool merged = false;       // `blob` holds the target merged with another person: position predicted
  cv::Point2d position_px;   // the chosen blob's centroid, or the prediction (merged, missed)
  std::string reason;        // why, for the report ("nearest --target", "cost 0.12 (...)", ...)
  // Which person is followed: 0 for the first target of the stream, one more
  // for each new one; -1 while none is. A target found again by its colour
  // after a loss keeps its number (docs/detector.md: A new person).
  int target_id = -1;
  bool new_target = false;   // this frame began following a new person (a new target_id)
};

// The HSV hue-saturation histogram (16 x 8 bins, sums to 1) of the pixels of
// `blob` in `bgr` (CV_8UC3); empty when bgr is empty. Throws
// std::invalid_argument when the blob's box is outside the image.
cv::Mat BlobColourHistogram(const cv::Mat& bgr, const Blob& blob);

// Follows one target through the frames of a stream. One per stream.
class TargetTracker {
 public:
  // Throws OptionsError when options.Check() fails.
  explicit TargetTracker(const TargetOptions& options = {});

  // Chooses the target among this frame's blobs (`bgr` may be empty, e.g.
  // for a mask: no colour then) and updates the target. `bgr`, the blobs and
  // the choice are in working pixels of `scale` (docs/detector.md: Working
  // size); the target point of the options is in frame pixels.
  TargetChoice Choose(const cv::Mat& bgr, const std::vector<Blob>& blobs, const WorkingScale& scale = {});

  // A frame without blobs to look at (warm-up, decode failure): the target
  // goes one frame unmatched.
  void SkipFrame();

  // Forgets the target (the next frame acquires one afresh, by the --target
  // point again); target numbers start again at 0.
  void Reset();

  // True while a target is followed.
  bool Active() const { return active_; }

 private:
  TargetOptions options_;
  bool active_ = false;
  bool acquired_once_ = false;  // the --target point chose the first target
  cv::Point2d position_px_;
  cv::Point2d velocity_px_;     // per frame
  double area_px_ = 0.0;
  double height_px_ = 0.0;
  cv::Mat histogram_;           // CV_32F, sums to 1; empty without colour
  int missed_ = 0;
  int target_id_ = -1;      // the number of the person followed, or of the last one
  int targets_started_ = 0; // new targets so far
  int matched_frames_ = 0;  // frames matched since the target was acquired
  // Matches after which a larger blob no longer replaces the target (5: a
  // speck of clutter seldom lasts that long near one place, a person does).
  static constexpr int kConfirmFrames = 5;
  // ... and a blob this many times larger than an unconfirmed target replaces
  // it (clutter specks on a real clip were 1/50 of a person's area; two
  // people differ by less than 4).
  static constexpr double kReplaceAreaRatio = 4.0;
  std::vector<cv::Point2d> others_px_;  // last frame's blobs that were not the target alone

  TargetChoice ChooseTarget(const cv::Mat& bgr, const std::vector<Blob>& blobs, const WorkingScale& scale);
};

}  // namespace hgpt::vision
