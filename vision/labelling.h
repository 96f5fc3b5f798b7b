#pragma once
// Which star-skeleton peak is which extremity (docs/design.md 6): the head above
// the centroid near the body axis, the feet the lowest peaks, the hands the
// most prominent of the rest, each with a confidence from its prominence; the
// pelvis from the silhouette's shape (docs/detector.md: Pelvis from the
// shape). Labels stay on their points across frames: each label has a
// constant-velocity Kalman filter in the body frame, a peak outside its
// Mahalanobis gate is not taken for it, and a pair (hands, feet) takes the
// assignment nearest the predictions (docs/detector.md: Extremities over
// time).
//
// Left/right: a silhouette cannot tell them apart. With no history, left_*
// is the point with the smaller image x (the body seen from behind); later
// frames keep each label on the point nearest its prediction. The tracker's
// likelihood is swap invariant, so a consistent labelling is what matters.

#include <opencv2/core.hpp>

#include <opencv2/video/tracking.hpp>

#include <array>
#include <optional>
#include <string>

#include "core/tracking/observation.h"
#include "vision/detector.h"

namespace hgpt::vision {

struct LabellingOptions {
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
  // A tip on the image's top row is a cut, except where a head stands
  // there: such a tip stays a head candidate (never a hand or a foot) when
  // the silhouette's run along the top row at it is at most this wide
  // (fraction of the blob height; a head is about 0.13 of a body's height,
  // shoulders 0.25), in [0, 1); 0: no tip on the top row is a candidate
  // (docs/detector.md: A body cut by the image border).
  double head_on_top_row_max_width = 0.16;
  // Such a head's confidence is multiplied by this, in (0, 1]: the head may
  // reach above the picture.
  double top_row_head_confidence = 0.5;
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
  // --- Pelvis (docs/detector.md: Pelvis from the shape) ---
  // Find the pelvis from the silhouette's shape: the row where the legs split
  // (the top of the background gap between them, followed up from the feet),
  // anchored by the head top (or blob top). Off by default: on rendered CMU
  // walks (8 azimuths x 2 elevations, tuned on 4 azimuths, scored on the
  // other 4) it placed the pelvis 0.025 body heights from the truth against
  // the fixed fraction's 0.014 on the same frames.
  bool pelvis_from_shape = false;
  // The pelvis is this fraction of the way from the head top down to the
  // leg split, in (0, 1) (0.62, tuned as above; the truth is the skeleton's
  // root).
  double pelvis_split_fraction = 0.62;
  // The leg gap must start below this fraction of the head-top-to-bottom
  // height (the legs alone reach so low; a hand beside the thigh does not),
  // in (0, 1).
  double pelvis_leg_zone = 0.8;
  // A leg split outside this band (fractions of the head-top-to-bottom
  // height) is not the crotch (knees together, thick legs overlapping in a
  // side view): the fixed fraction is used instead. 0 < min < max < 1.
  double pelvis_split_min = 0.4;
  double pelvis_split_max = 0.66;
  // The fixed fraction, the fallback of the shape and the rule when it is
  // off: the pelvis this fraction of the way from the head top (or the blob
  // top when the head is not found) down to the blob bottom, in (0, 1); its
  // x is the middle of the silhouette's run of pixels on that row nearest
  // the centroid. (0.39: the skeleton root's mean, 0.393, on rendered CMU
  // walks at azimuths 0, 90, 180, 270 and elevations 0 and 30, from the
  // detected head top and blob bottom; docs/detector.md: Pelvis from the
  // shape.)
  double pelvis_height_fraction = 0.39;
  // A blob that reaches the side or the bottom of the image is a body
  // partly out of the picture: its shape gives no pelvis (the fixed
  // fraction runs to the cut, the row's middle is the cut's), and a pelvis
  // held at the border is not the person's image motion. True: such a frame
  // reports no pelvis (CutBySideOrBottom; docs/detector.md: A body cut by
  // the image border).
  bool no_pelvis_when_cut = true;
  // A blob that reaches the bottom row has its lower body out of the
  // picture: its lowest tips may be hands, cut legs or feet, and the rules'
  // centroid and height are the cut blob's. True: such a frame reports
  // neither feet nor hands from the tips the feet rule picks (docs/detector.md:
  // A body cut by the image border).
  bool no_feet_when_cut_below = true;

  // --- Temporal association (docs/detector.md: Extremities over time) ---
  // A point farther than this (fraction of the blob height, relative to the
  // body centroid) from its prediction is not the same point, whatever its
  // filter's gate says (> 0).
  double max_jump = 0.3;
  // A label unseen for more than this many frames forgets its history and is
  // assigned again by the geometric rule (>= 0).
  int max_track_gap_frames = 5;
  // Each label's constant-velocity Kalman filter, in the body frame (offsets
  // from the centroid in blob heights, per frame). Measurement noise of a
  // star-skeleton tip, blob heights (> 0).
  double kalman_measurement_sigma = 0.02;
  // Acceleration noise: std of the velocity change per frame, blob heights
  // per frame (> 0).
  double kalman_acceleration_sigma = 0.02;
  // Std of the unknown velocity of a new track, blob heights per frame (> 0).
  double kalman_initial_velocity_sigma = 0.05;
  // A peak whose squared Mahalanobis distance from its label's prediction
  // exceeds this is not that point (chi-square, 2 degrees of freedom: 13.8
  // is the 0.999 quantile), > 0.
  double kalman_gate_chi2 = 13.8;
  // A tracked label whose peak is missing or gated out is reported at its
  // prediction, visible, for up to this many frames in a row (0: reported
  // not visible at once), with its last confidence times
  // predicted_confidence_factor per missed frame; >= 0, and at most
  // max_track_gap_frames.
  int predicted_frames = 0;
  // In (0, 1].
  double predicted_confidence_factor = 0.5;

  // False (with the field and value in *error unless error is null) when a field is out of range.
  bool Check(std::string* error) const;
};

// True when `box` reaches the first or last column or the last row of an
// image of `image` size: the body is cut by the side or the bottom of the
// picture. The top row is left out: a head cut off there still leaves the
// fixed fraction's pelvis close (docs/detector.md: A body cut by the image
// border).
bool CutBySideOrBottom(const cv::Rect& box, cv::Size image);
// True when `box` reaches the last row: the body's lower part is below the
// picture (no_feet_when_cut_below).
bool CutByBottom(const cv::Rect& box, cv::Size image);

// The width in pixels of the run of set pixels on the top row of
// `silhouette` (8-bit) through column x (rounded, clamped into the image);
// 0 when that pixel is not set. Throws std::invalid_argument for an empty or
// non-8-bit mask.
double TopRowRunWidth(const cv::Mat& silhouette, double x);

// Where a frame's pelvis came from (docs/detector.md: Pelvis from the shape).
enum class PelvisSource {
  kLegSplit,        // the leg split found on the silhouette, anchored by the head top
  kHeightFraction,  // the fixed fraction of the height (no usable leg split, or pelvis_from_shape off)
};

// "leg_split" or "height_fraction".
const char* PelvisSourceName(PelvisSource source);

// The pelvis of one silhouette and how it was found.
struct PelvisEstimate {
  cv::Point2d point_px;
  // How sure the estimate is, in (0, 1], as the ratio of measured errors
  // (docs/detector.md: Pelvis from the shape): 1 for the fixed fraction from
  // the head top, 0.5 for the leg split (its error was 1.8 times larger),
  // each halved when the blob top stands in for the head top.
  double confidence = 0.0;
  PelvisSource source = PelvisSource::kHeightFraction;
  // The top and bottom anchors used (image rows, px): the head top (or blob
  // top) and the blob bottom.
  double top_px = 0.0;
  double bottom_px = 0.0;
  // The leg split when one was found (also when it fell outside the band):
  // the top edge of the gap between the legs (px, a half-integer row edge)
  // and the gap's middle column at its top; -1 when none.
  double split_y_px = -1.0;
  double split_x_px = -1.0;
  // Rows over which the gap was followed up from where it started.
  int gap_rows = 0;
  // Why the shape gave no answer (empty with kLegSplit).
  std::string fallback_reason;
};

// The pelvis of `silhouette` (CV_8UC1, 0 = background) whose person blob has
// box `blob_box` and centroid `centroid_px`; `head_top_y_px` is the head's
// row when the head was found. Throws std::invalid_argument when the
// silhouette is empty or not CV_8UC1.
PelvisEstimate EstimatePelvis(const cv::Mat& silhouette, const cv::Rect& blob_box, const cv::Point2d& centroid_px,
                              std::optional<double> head_top_y_px, const LabellingOptions& options);

// Labels the peaks of one person frame after frame. One per video stream.
class ExtremityLabeller {
 public:
  // Throws OptionsError when options.Check() fails.
  explicit ExtremityLabeller(const LabellingOptions& options = {});

  // Labels one frame's blob: sets points_px, visible and confidence of the
  // five extremities and the pelvis in *observation (frame_index and time_ns
  // are left alone), and updates the tracks. `report` needs the blob's box,
  // centroid and silhouette (SelectPersonBlob) and its peaks
  // (StarSkeletonPeaks); throws std::invalid_argument when the silhouette is
  // empty.
  void Label(const DetectorReport& report, FrameObservation* observation);

  // A frame without a person (no blob, warm-up, decode failure): every track
  // goes one frame unseen, and forgets its history after more than
  // max_track_gap_frames.
  void SkipFrame();

  // Forgets every track.
  void Reset();

  // True while `label` (an extremity index, 0 to kNumExtremities - 1) has a
  // history that the next frame is matched to.
  bool HasTrack(int label) const;

  // Where `label`'s filter expects its point in the next frame, relative to
  // the centroid in blob heights, and the covariance of a peak there (the
  // filter's position covariance plus the measurement noise); empty without a
  // track. Throws std::invalid_argument for a label out of range.
  std::optional<cv::Point2d> PredictedOffset(int label, cv::Matx22d* innovation_covariance = nullptr) const;

  // The pelvis of the last labelled frame and how it was found.
  const PelvisEstimate& LastPelvis() const { return last_pelvis_; }

 private:
  struct Track {
    Track() = default;
    // Copies clone the filter's matrices (cv::Mat copies share their data), so
    // a copied labeller goes on independently.
    Track(const Track& other);
    Track& operator=(const Track& other);
    Track(Track&&) noexcept = default;
    Track& operator=(Track&&) noexcept = default;

    bool active = false;
    // State (x, y, vx, vy): offset from the centroid in blob heights and its
    // velocity per frame; predicted to the coming frame after each frame.
    cv::KalmanFilter filter;
    int frames_unseen = 0;     // frames in a row without a taken peak
    double confidence = 0.0;   // the last taken peak's
  };

  // A new track at `offset` (blob heights).
  void StartTrack(Track* track, const cv::Point2d& offset) const;
  // Squared Mahalanobis distance of `offset` from the track's prediction.
  double GateDistance2(const Track& track, const cv::Point2d& offset) const;
  // The track goes one frame without a peak: forgets after max_track_gap_frames.
  void Miss(Track* track) const;

  LabellingOptions options_;
  std::array<Track, kNumExtremities> tracks_{};
  PelvisEstimate last_pelvis_;
};

}  // namespace hgpt::vision
