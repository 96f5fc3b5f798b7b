#pragma once
// Starting the tracker without a typed-in view, and the motion cue that tells
// mirror views apart (docs/design.md 4.1, paper Fig. 9).
//
// Automatic start: at the filter's first frame every grid view is scored by
// the best eq. 23 likelihood over the set's training frames (the shape the
// view model was trained on, with the scale fitted), and the particles are
// drawn from a tempered softmax of those scores mixed with a uniform share
// over the grid's range. Mirror views score alike (a silhouette or six points
// from theta and from 180 - theta are the same picture up to the left/right
// labels), so both stay populated until the motion cue separates them.
//
// Motion cue: with a static camera a walker's pelvis moves across the image at
// S * (r_V . v) px per frame, down it at S * (d_V' . v) (d_V' the camera's
// down axis), and the scale changes at d ln S = (d_V . v) / R per frame,
// where v is the mean training step in the heading frame, r_V the camera's
// right axis, d_V the direction to the camera and R = focal / S the camera
// distance. A view whose predicted image motion disagrees with the observed
// one (a walker to the image left is seen from the left side, theta = 90; an
// approaching one from the front; one that comes down the picture from
// above) is down-weighted. docs/design.md: The pelvis off the optical axis,
// The vertical rate.

#include <optional>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/geometry/view_sphere.h"
#include "core/tracking/likelihood.h"
#include "core/tracking/model_set.h"
#include "core/tracking/observation.h"

namespace hgpt {

struct AutoViewOptions {
  // true: no view prior; the first frame's grid search seeds the particles
  // (initial_view and initial_view_spread_deg are then unused).
  bool enabled = false;
  // The search's softmax uses eq. 23 with sigma multiplied by this, >= 1, so
  // that one frame does not settle the view.
  double search_sigma_factor = 3.0;
  // Share of the particles drawn uniformly over the grid's range, in [0, 1].
  double uniform_fraction = 0.25;
  // During the first hold_frames model frames (>= 0) of the filter (video
  // frames at the models' rate; docs/design.md: Frames at another rate than
  // the models') ...
  int hold_frames = 45;
  // ... each particle jumps to its left/right mirror (360 - theta) with this
  // probability per model frame, in [0, 1], so that the side the search liked less
  // is not lost before the motion cue has spoken. The front/back mirror
  // (180 - theta) scores exactly as well in the search, so both are seeded;
  // jumping there too let a walker seen at 252 deg flip to 288 deg once the
  // hold had let the weak depth cue be outvoted (synthetic 35_01, 60 frames).
  // Only a particle below elevation_floor_deg jumps to its front/back mirror
  // (with the elevation prior on), with the same probability.
  double mirror_jump_probability = 0.05;
  // A prior on the camera's elevation (docs/design.md: The elevation prior):
  // the front/back mirror of (theta, phi) is (180 - theta, -phi), so views
  // that fit the points alike differ in the sign of phi, and cameras look at
  // people from about hip height or above. Each frame a particle whose phi
  // is below elevation_floor_deg gets the log-factor -0.5 ((floor - phi) /
  // elevation_sigma_deg)^2; at or above it, 0. Off when elevation_sigma_deg
  // is 0 (> 0 or 0; floor in [-90, 90]).
  double elevation_floor_deg = -5.0;
  double elevation_sigma_deg = 10.0;
  bool Check(std::string* error) const;
};

// The elevation prior's per-frame log-factor for `view` (0 when off).
double ElevationLogPrior(const AutoViewOptions& options, const ViewAngles& view);

struct MotionCueOptions {
  // Weigh particles by the image motion of the pelvis and of the scale
  // (a static camera only; off for a camera that follows the person).
  bool enabled = false;
  // Length of the least-squares window for the pelvis velocity and d ln S,
  // seconds of the frames' time_ns, > 0 (at least 4 frames must fall in it).
  double window_s = 0.5;
  // Std of the lateral rate in units of the training walking speed, > 0.
  double lateral_sigma = 0.35;
  // Std of the depth rate, same units, > 0 (larger: R is often a guess).
  double depth_sigma = 0.6;
  // Std of the vertical rate of the pelvis, same units, >= 0; 0 leaves the
  // vertical rate out (a camera with roll, a walk up a slope). A walker who
  // approaches a camera that looks down moves down the image at speed x
  // sin phi: the one rate that sees the camera's elevation (docs/design.md:
  // The vertical rate).
  double vertical_sigma = 0.35;
  // Camera distance used when TrackerOptions::focal_px is 0, metres, > 0.
  double nominal_distance_m = 5.0;
  // The walker's speed may differ from the training speed by this factor
  // either way (>= 1): the prediction is rescaled by the best ratio within it.
  double speed_ratio_max = 1.6;
  // Frames whose observed image motion is slower than this share of the
  // training speed give no cue (standing, turning on the spot), in [0, 1).
  double min_speed = 0.3;
  // Add each observed rate's own uncertainty, the standard error of its
  // least-squares slope over the window, to that rate's sigma (docs/design.md:
  // The rates' own noise). A small, far or jittery person, or a low frame
  // rate, then gives a weak cue instead of a confident wrong one.
  bool slope_noise = true;
  bool Check(std::string* error) const;
};

// Per-view scores of one frame for the automatic start.
struct ViewSearchResult {
  std::vector<double> log_score;   // per grid view: best tempered eq. 23 log-likelihood
  std::vector<int> best_frame;     // per grid view: the training frame that gave it
  std::vector<double> best_scale;  // per grid view: its fitted S, px per m
  std::vector<double> cdf;         // cumulative start distribution over the grid views (last = 1)
};

// Scores every view of the set's grid on `obs` (at least two extremities
// seen, else every score is 0) and builds the start distribution.
// `pelvis_known` as in the tracker (eq. 23 anchored on the pelvis, or the
// free-pelvis form). Deterministic; `max_threads` as TrackerOptions.
// With `ray`, each grid view compares the points as the virtual camera along
// the ray at its elevation sees them (docs/design.md: The camera along the ray).
ViewSearchResult SearchGridViews(const HierarchicalModelSet& models, const FrameObservation& obs, bool pelvis_known,
                                 const LikelihoodOptions& likelihood, const AutoViewOptions& options,
                                 int max_threads, const std::optional<FrameRay>& ray = std::nullopt);

// The mirror views of a view. Orthographic projections from (theta, phi) and
// from (180 - theta, -phi) are the same picture of a body mirrored left to
// right, which a walker is up to its labels and half a gait cycle
// (front/back mirror); from (360 - theta, phi) the picture is mirrored in u
// (left/right mirror), which only the gait's direction gives away.
ViewAngles FrontBackMirror(const ViewAngles& view);
ViewAngles LeftRightMirror(const ViewAngles& view);

// The image motion of a pelvis, in metres per second at the pelvis.
struct ImageRates {
  double lateral = 0.0;   // (du/dt) / S, to the image right
  double depth = 0.0;     // (d ln S / dt) Z with Z = f / S, towards the camera
  double vertical = 0.0;  // (dv/dt) / S, down the image
  // (d ln h / dt) Z, h the image length of a short vertical segment at the
  // pelvis: what the head-to-pelvis distance shows. The depth rate plus the
  // change of the segment's foreshortening, which a camera that looks down
  // at an approaching walker sees (22 % of the depth rate at 25 degrees).
  double torso = 0.0;
};

// The image motion a static camera shows of a pelvis that moves at
// `velocity_m_per_s` (heading frame, x left, z forward) seen from `view`
// (docs/design.md: The pelvis off the optical axis, The vertical rate).
// Without `off_axis`, weak perspective about the pelvis: lateral = r_V . v,
// vertical = the view's down axis . v, depth = d_V . v. With off_axis =
// ((u - cx) / f, (v - cy) / f), the pelvis's place in the image, a level
// pinhole camera (no roll) whose pitch puts it at the view's elevation:
// lateral = dX/dt - x_n dZ/dt, vertical = dY/dt - y_n dZ/dt and depth =
// -dZ/dt in the camera's frame. The motion cue compares the observed scale
// signal with `torso`.
ImageRates PredictImageRates(const ViewAngles& view, const Vec3& velocity_m_per_s, const std::optional<Vec2>& off_axis);

// The observed image motion of the pelvis and of the scale over a sliding
// window, and the per-particle factor it gives.
class MotionCue {
 public:
  // `velocities_m_per_s`: each motion's mean training root velocity in the
  // heading frame (x left, z forward; MeanTrainingStep x the set's fps), in
  // the tracker's motion order; a particle is compared with its own
  // motion's velocity (docs/design.md 4.1: Motion cue). Empty, or every
  // speed 0: the cue is never active. `focal_px` 0 uses nominal_distance_m.
  // With focal_px > 0 and a principal point, the prediction is a pinhole
  // camera's, with the pelvis where it was last seen in the image
  // (PredictImageRates); without a principal point the pelvis is taken on
  // the optical axis.
  MotionCue(const MotionCueOptions& options, std::vector<Vec3> velocities_m_per_s, double focal_px,
            std::optional<Vec2> principal_point_px = std::nullopt);
  // One motion.
  MotionCue(const MotionCueOptions& options, const Vec3& velocity_m_per_s, double focal_px,
            std::optional<Vec2> principal_point_px = std::nullopt)
      : MotionCue(options, std::vector<Vec3>{velocity_m_per_s}, focal_px, principal_point_px) {}
  void Reset();
  // Adds a frame's observed pelvis (u, v) and head-to-pelvis distance (the
  // scale signal) at its time_ns; a frame without the pelvis adds nothing. Rates
  // are per second, so a video at another rate than the models' is fine.
  void AddObservation(const FrameObservation& obs);
  // The filter's latest scale estimate, for the speed check of Active().
  void AddScale(double scale_px_per_m);
  // True when both windows hold enough samples and the image motion is at
  // least min_speed of the slowest motion's training speed.
  bool Active() const { return active_; }
  // Observed rates over the windows: pelvis u and v in px per s, ln S per s,
  // and their standard errors (FitSlope).
  double LateralRatePx() const { return u_rate_; }
  double VerticalRatePx() const { return v_rate_; }
  double LogScaleRate() const { return log_s_rate_; }
  double LateralRateErrorPx() const { return u_se_; }
  double VerticalRateErrorPx() const { return v_se_; }
  double LogScaleRateError() const { return log_s_se_; }
  // log factor of a particle of motion `motion` (index into the velocities)
  // at `view` and scale S (0 when not Active() or that motion has no speed).
  // Throws std::out_of_range for another motion index.
  double LogFactor(const ViewAngles& view, double scale_px_per_m, int motion = 0) const;

 private:
  void Update();
  MotionCueOptions options_;
  std::vector<Vec3> step_m_;     // per motion
  std::vector<double> speed_m_;  // their norms
  double min_speed_m_ = 0.0;     // the slowest positive one
  double focal_px_ = 0.0;
  std::optional<Vec2> principal_point_px_;
  // The newest pelvis's ((u - cx) / f, (v - cy) / f); unset without a
  // focal length and a principal point.
  std::optional<Vec2> off_axis_;
  std::vector<Vec2> pelvis_;   // (t in s, u)
  std::vector<Vec2> pelvis_v_;  // (t in s, v)
  std::vector<Vec2> log_s_;    // (t, ln head-to-pelvis distance)
  double scale_px_per_m_ = 0.0;
  double u_rate_ = 0.0;
  double v_rate_ = 0.0;
  double log_s_rate_ = 0.0;
  double u_se_ = 0.0;
  double v_se_ = 0.0;
  double log_s_se_ = 0.0;
  bool active_ = false;
};

// The mean training root step per frame in the heading frame (x left, z forward).
Vec3 MeanTrainingStep(const HierarchicalModelSet& models);

// Least-squares slope of y over x of the samples (x, y); 0 with fewer than two
// distinct x.
double LeastSquaresSlope(const std::vector<Vec2>& samples);

// The slope with its standard error: sqrt(sum of squared residuals / (n - 2)
// / sum (x - mean x)^2), the textbook estimate for a straight line with
// independent noise. The error is infinite with fewer than three samples or
// fewer than two distinct x (nothing to estimate it from).
struct SlopeFit {
  double slope = 0.0;
  double std_error = 0.0;
};
SlopeFit FitSlope(const std::vector<Vec2>& samples);

}  // namespace hgpt
