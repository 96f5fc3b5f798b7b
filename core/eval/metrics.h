#pragma once
// Error measures of the experiments (docs/design.md section 5).

#include <cmath>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/skeleton.h"
#include "core/tracking/observation.h"

namespace hgpt {

// RMS joint-angle error in degrees (paper 4.1.3 and 4.2: the mean over
// degrees of freedom and frames of the squared angle difference, then the
// root). Differences are wrapped to (-180, 180]. `columns` selects the DOFs
// (empty: all). Rows are frames.
double RmsAngleErrorDeg(const MatX& estimate_deg, const MatX& truth_deg, const std::vector<int>& columns = {});

// Mean absolute angle error in degrees, same conventions.
double MeanAbsAngleErrorDeg(const MatX& estimate_deg, const MatX& truth_deg, const std::vector<int>& columns = {});

// Columns of a data matrix whose standard deviation over the rows exceeds
// min_std (DOFs that actually move; constant channels such as CMU's fingers
// would only dilute an average).
std::vector<int> MovingColumns(const MatX& data, double min_std = 1e-6);

// Mean Euclidean distance between corresponding 3-D points (metres); both
// sets hold one point per column.
double MeanPointErrorM(const Eigen::Matrix3Xd& estimate, const Eigen::Matrix3Xd& truth);

// PA-MPJPE: MeanPointErrorM after the similarity transform (rotation,
// translation and scale; Umeyama 1991, Eigen::umeyama) that best maps the
// estimate onto the truth. At least 3 points.
double ProcrustesPointErrorM(const Eigen::Matrix3Xd& estimate, const Eigen::Matrix3Xd& truth);

// The left/right twin of every joint of `skeleton`, by CMU's naming: a joint
// "lX" and a joint "rX" are twins; any other joint ("lowerback", "head") is
// its own. twin[twin[j]] == j.
std::vector<int> LeftRightTwins(const Skeleton& skeleton);

// The left/right mirror of a pose in the body heading frame (one point per
// joint, columns in skeleton order; x lateral, y up, z forward): x negated
// and each joint's point moved to its twin's column. Mirroring twice gives
// the pose back.
Eigen::Matrix3Xd MirrorLeftRight(const Eigen::Matrix3Xd& points, const std::vector<int>& twin);

// MPJPE that forgives the left/right mirror (docs/design.md: The mirror
// a side view cannot see): the smaller of MeanPointErrorM(estimate, truth)
// and MeanPointErrorM(MirrorLeftRight(estimate), truth). From the side,
// unlabelled extremities look the same for a pose and its mirror (the other
// leg forward), so the gap between the two errors is what that ambiguity
// costs.
double MirrorAwarePointErrorM(const Eigen::Matrix3Xd& estimate, const Eigen::Matrix3Xd& truth,
                              const std::vector<int>& twin);

// How well a tracker's motion labels follow the truth (docs/design.md:
// Several motions). Frames with a truth label < 0 are not scored.
struct MotionLabelScore {
  int scored = 0;             // frames with a truth label
  double accuracy = 0.0;      // fraction of them labelled right
  // Fraction labelled right among the frames at least settle_frames after
  // the last change of the truth label (and after the clip's first frame).
  double settled_accuracy = 0.0;
  int settled = 0;            // frames counted in settled_accuracy
  int switches = 0;           // changes of the truth label
  // Mean over the switches of the frames from the change until the label
  // is right and stays right for the rest of that segment; a switch never
  // followed counts the segment's length.
  double mean_frames_to_switch = 0.0;
};
MotionLabelScore ScoreMotionLabels(const std::vector<int>& estimate, const std::vector<int>& truth, int settle_frames);

// Mean great-circle error between two view sequences, degrees.
double MeanViewErrorDeg(const std::vector<ViewAngles>& estimate, const std::vector<ViewAngles>& truth);

// 2-D detection error against the truth, accumulated over frames. A point
// counts when the detector reports it visible and the truth has it in the
// image. For the hands and for the feet, the better of the straight and the
// swapped left/right assignment is taken (more matched points first, then the
// smaller error): a silhouette cannot tell left from right, and the tracker's
// likelihood (eq. 23) is swap-invariant too.
struct DetectionError {
  double sum_px = 0.0;    // sum of matched point errors
  double max_px = 0.0;    // largest matched point error
  int matched = 0;        // detected points matched to a true point in the image
  int truth_visible = 0;  // true points in the image
  int spurious = 0;       // points reported visible whose true point is not in the image
  double MeanPx() const { return matched > 0 ? sum_px / matched : 0.0; }
  // Fraction of the true points in the image that were detected.
  double Recall() const { return truth_visible > 0 ? static_cast<double>(matched) / truth_visible : 0.0; }
};
void AccumulateDetectionError(const FrameObservation& detected, const FrameObservation& truth, DetectionError* error);

// Mean and sample standard deviation of a list of numbers.
struct MeanSpread {
  double mean = 0.0;
  double stddev = 0.0;
  int count = 0;
  // The standard error of the mean, stddev / sqrt(count) (0 for fewer than
  // two values): two means that differ by less than about twice their
  // standard errors are not told apart by the trials.
  double StandardError() const { return count > 1 ? stddev / std::sqrt(static_cast<double>(count)) : 0.0; }
};
MeanSpread Summarize(const std::vector<double>& values);

}  // namespace hgpt
