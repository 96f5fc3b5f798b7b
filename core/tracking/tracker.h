#pragma once
// Particle-filter trackers (paper 3.3 eq. 14-18, and 5.2): the hierarchical
// tracker over per-view partial models, and the paper's baseline
// "conventional GPDM" tracker over the full-body model, behind one
// interface so every experiment runs both.
//
// Particle state (docs/design.md 4): Phi = [V = (theta, phi), x, S]. The
// hierarchical tracker's x is x_part in the latent space of the view model
// nearest to V; the baseline's x is x_all. Each particle draws from its own
// counter-based random stream keyed by (seed, step, particle), so a run is
// identical for a given seed whatever the thread count.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/geometry/view_sphere.h"
#include "core/tracking/likelihood.h"
#include "core/tracking/model_set.h"
#include "core/tracking/observation.h"
#include "core/tracking/view_modes.h"
#include "core/tracking/view_prior.h"

namespace hgpt {

enum class TrackerKind {
  kHierarchical,  // the paper's method: partial per-view models lifted by r_V
  kBaseline,      // conventional GPDM: full-body model, projected reconstruction
};
std::string TrackerKindName(TrackerKind kind);

struct TrackerOptions {
  // Number of particles N. The paper used 100 (4.2), which `eval tracking`
  // keeps; 300 tracks the held-out walk and jog better for about half a
  // millisecond more per frame (docs/design.md: Several motions).
  int num_particles = 300;
  // Seed of every random draw.
  uint64_t seed = 1;
  // Std of the latent transition noise, in units of the model's mean latent
  // step between training frames.
  double latent_noise = 0.5;
  // Std of the latent spread at initialisation, same units.
  double initial_latent_noise = 1.0;
  // Std of the per-frame random walk of theta and phi, degrees.
  double view_noise_deg = 2.0;
  // Std of the per-frame random walk of ln S.
  double scale_noise = 0.02;
  // Eq. 23 settings.
  LikelihoodOptions likelihood;
  // Eq. 23's sigma in body heights (docs/design.md: Sigma in body heights):
  // > 0, each frame's sigma is this fraction of the body's image height in
  // that frame (the head top to the farther foot tip; the last such height
  // while one of them is missing), and at least sigma_floor_px; until a
  // frame shows both, likelihood.sigma_px. 0: likelihood.sigma_px always.
  // In [0, 0.5]. The same person filmed at half the resolution then gets the
  // same estimate, which a sigma in pixels cannot give.
  double sigma_height_fraction = 0.0;
  // The smallest sigma that sigma_height_fraction gives, pixels, > 0: the
  // detector's errors do not shrink below a pixel or two.
  double sigma_floor_px = 2.0;
  // true: observations are taken relative to the observed pelvis (paper
  // eq. 23). false: the pelvis is one more point under a free translation
  // (for detectors whose pelvis is a rough heuristic).
  bool pelvis_anchor = true;
  // Resample when the effective sample size falls below this fraction of N.
  double resample_threshold = 0.5;
  // Keep every particle at initial_view (E2, or a camera that follows).
  bool fixed_view = false;
  // Move the view with the root motion of the nearest training frame (paper
  // 5.2, Fig. 9). Off: a plain random walk.
  bool view_dynamics = true;
  // Advance the dynamics by the frames' own times (time_ns) at the models'
  // rate: a 10 fps video steps 30 fps models three model frames per video
  // frame, a 60 fps one every other video frame (docs/design.md: Frames at
  // another rate than the models'). False: one model frame per video frame.
  bool dynamics_at_frame_time = true;
  // Compare the points in a virtual camera that looks along the ray to the
  // pelvis, each particle's at its own elevation (docs/design.md: The camera
  // along the ray): eq. 23's weak perspective then holds off the optical
  // axis too, where a real camera shears and rolls the body. Needs focal_px
  // and principal_point_px; S is then f over the distance along the ray.
  bool rectify_to_ray = true;
  // Focal length of the camera in pixels, for the translation part of the
  // view change (camera distance = focal / S). 0 ignores the translation,
  // unless a video pipeline fills it in from assumed_fov_deg (ForImageSize).
  double focal_px = 0.0;
  // Horizontal field of view, degrees, assumed for a video whose focal_px is
  // not given (docs/design.md: The assumed field of view); 0: none, the
  // translation part is ignored. In [0, 170].
  double assumed_fov_deg = 60.0;
  // The camera's principal point, pixels. With focal_px, the motion cue and
  // the view dynamics see the pelvis where it is in the image, off the
  // optical axis (docs/design.md: The pelvis off the optical axis); unset,
  // the pelvis is taken on the axis. ForImageSize sets the image centre.
  std::optional<Vec2> principal_point_px;
  // Prior of the view at the first frame.
  ViewAngles initial_view{0.0, 0.0};
  // Std of that prior, degrees.
  double initial_view_spread_deg = 10.0;
  // Start without a view prior, from a search over the grid (docs/design.md
  // 4.6); initial_view is then unused.
  AutoViewOptions auto_view;
  // The pelvis's and the scale's image motion as a view cue (static camera;
  // docs/design.md 4.1). Ignored with fixed_view.
  MotionCueOptions motion_cue;
  // How PoseEstimate::view_modes are found.
  ViewModeOptions view_modes;
  // The pose estimate (docs/design.md: The pose estimate): > 0, the mean of
  // the heaviest mode of the particles' full-body latent points, clustered
  // within this many of the full-body model's mean training steps; 0, the
  // mean of them all (paper eq. 16), which lies between the modes of a
  // posterior split between two gait phases.
  double pose_mode_radius = 3.0;
  // Hierarchical tracker (docs/design.md: The refined pose): > 0, the lifted
  // pose estimate is refined against the frame's points through the
  // full-body model (eq. 23 at the estimate's view and scale), held to the
  // lift (eq. 24) by a Gaussian of this many mean full-body training steps;
  // 0: the lift as it is.
  double pose_refine_radius = 0.0;
  // The filter starts at the first frame showing at least this many points
  // (extremities and pelvis), in [1, 6]: one point fixes neither the scale
  // nor, with a free pelvis, anything at all. Frames before it wait.
  int min_points_to_start = 2;
  // Scale used when the first frame shows fewer than two extremities.
  double default_scale_px_per_m = 200.0;
  // Threads of the particle loop (0: all cores). Results do not depend on it.
  int max_threads = 0;
  // Several motions (docs/design.md: Several motions): each particle carries
  // a motion label; at every model frame (dynamics_at_frame_time) it moves
  // to another motion of the set with this probability, at the other
  // motion's training frame nearest to its pose. In [0, 1]; ignored for a
  // single-motion set.
  double motion_switch_probability = 0.03;
  // Label of the only motion the particles may take (e.g. "walk"); empty:
  // every motion of the set, the particles split evenly at the start.
  std::string fixed_motion;
  bool Check(std::string* error) const;
};

// The estimate for one frame.
struct PoseEstimate {
  uint64_t frame_index = 0;
  int64_t time_ns = 0;
  VecX y_all;                   // joint angles, the feature layout of the model set (degrees)
  LatentPoint x_all = LatentPoint::Zero();  // full-body latent estimate (eq. 16 mean, lifted by eq. 24)
  ViewAngles view;              // relative view estimate: the mean of the heaviest view mode
  std::vector<ViewMode> view_modes;  // the view posterior's main modes, heaviest first (docs/design.md 4.1)
  double scale_px_per_m = 0.0;  // S estimate
  // Where the fit of eq. 23 puts the pelvis in the image: the particles'
  // weighted mean of the observed pelvis (anchored) or of the translation
  // that best aligns their points (free pelvis; docs/design.md: The fitted
  // pelvis). Unset when no point was seen. A reprojection is drawn there.
  std::optional<Vec2> pelvis_px;
  // Set when S and the view belong to the virtual camera along the ray to
  // the pelvis (TrackerOptions::rectify_to_ray): the camera's focal length
  // and principal point, through which a reprojection must go
  // (docs/design.md: The camera along the ray). Unset: weak perspective
  // about the pelvis in the image.
  std::optional<Vec2> ray_camera_principal_point_px;
  double ray_camera_focal_px = 0.0;
  double ess = 0.0;             // effective sample size before resampling
  bool resampled = false;
  double log_evidence = 0.0;    // log mean likelihood of the particles
  int observed_points = 0;      // extremities seen in this frame
  int nearest_training_frame = 0;  // by y_all (the root path of the track files steps from it)
  // The motion of the estimate (index into the model set's motions, see
  // HierarchicalModelSet::MotionModels): the one with the largest posterior.
  int motion = 0;
  // Posterior of each motion: the summed weights of its particles (sums to 1).
  std::vector<double> motion_posterior;
  // False until the first frame with min_points_to_start points seen: the
  // filter waits (no particle moves, no random draw is used), the view is
  // the initial view and the pose is the first training frame's.
  bool started = false;
};

// f / Z of the estimate's pelvis seen at `pelvis_px`, Z its depth along the
// optical axis: S itself for weak perspective in the image; along the ray
// (PoseEstimate::ray_camera_*) S is f over the distance along the ray, so
// S times the ray's length (docs/design.md: The camera along the ray).
double ImageScalePxPerM(const PoseEstimate& estimate, const Vec2& pelvis_px);

// A read-only copy of the particles (for the GUI and tests).
struct ParticleSnapshot {
  std::vector<ViewAngles> view;
  std::vector<int> view_index;
  std::vector<LatentPoint> x;      // the tracked latent (x_part or x_all)
  std::vector<LatentPoint> x_all;  // lifted to the full-body latent
  std::vector<double> weight;      // normalised weights of the last frame
  std::vector<double> scale_px_per_m;
  std::vector<int> motion;         // motion index of each particle
};

class Tracker {
 public:
  virtual ~Tracker() = default;
  // Processes one frame; the first call with min_points_to_start points seen
  // (counting from Reset) draws the particles from the prior and the frame's
  // own observation. Frames before it give estimates with started = false.
  virtual PoseEstimate Step(const FrameObservation& obs) = 0;
  // Forgets every frame seen.
  virtual void Reset() = 0;
  virtual TrackerKind kind() const = 0;
  virtual const TrackerOptions& options() const = 0;
  virtual ParticleSnapshot Snapshot() const = 0;
};

// Builds a tracker on a model set (which must outlive it), over all its
// motions. Throws OptionsError for bad options and std::invalid_argument when
// the model set lacks what the tracker needs (no view models for the
// hierarchical one, or no motion labelled options.fixed_motion).
std::unique_ptr<Tracker> MakeTracker(TrackerKind kind, const HierarchicalModelSet& models,
                                     const TrackerOptions& options);

// Full-body joint positions (heading frame, pelvis at the origin) of a y_all
// row: the reconstruction the baseline projects, and what BVH output shows.
SkeletonPose ReconstructPose(const HierarchicalModelSet& models, const VecX& y_all);

// The five extremities relative to the pelvis in the heading frame (3 x 5)
// for a y_all row.
Extremities3D ReconstructExtremities(const HierarchicalModelSet& models, const VecX& y_all);

// The focal length in pixels a tracker of an image `image_width` pixels wide
// uses: options.focal_px when it is > 0; else that of a pinhole camera with
// options.assumed_fov_deg of horizontal field of view, (W / 2) / tan(fov / 2);
// else (no assumed view, or no width) 0.
double EffectiveFocalPx(const TrackerOptions& options, int image_width);

// `options` for a video of that size: focal_px set to
// EffectiveFocalPx(options, image_width), and an unset principal point to the
// image centre (ImageCentrePx) when the size is known.
TrackerOptions ForImageSize(TrackerOptions options, int image_width, int image_height);

}  // namespace hgpt
