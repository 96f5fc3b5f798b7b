#pragma once
// Which star-skeleton peak is which extremity (method.md 6): the head above
// the centroid near the body axis, the feet the lowest peaks, the hands the
// most prominent of the rest, each with a confidence from its prominence; the
// pelvis from the silhouette. Labels stay on their points across frames:
// each track predicts where its point goes, and a pair (hands, feet) takes
// the assignment nearest the predictions.
//
// Left/right: a silhouette cannot tell them apart. With no history, left_*
// is the point with the smaller image x (the body seen from behind); later
// frames keep each label on the point nearest its prediction. The tracker's
// likelihood is swap invariant, so a consistent labelling is what matters.

#include <opencv2/core.hpp>

#include <array>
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

 private:
  struct Track {
    bool active = false;
    cv::Point2d offset;    // position relative to the centroid, in blob heights
    cv::Point2d velocity;  // per frame, in blob heights
    int frames_unseen = 0;
  };

  LabellingOptions options_;
  std::array<Track, kNumExtremities> tracks_{};
};

}  // namespace hgpt::vision
