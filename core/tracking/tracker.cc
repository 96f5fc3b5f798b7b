#include "core/tracking/tracker.h"
#include "core/common/check_option.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "core/common/error.h"
#include "core/common/parallel_for.h"
#include "core/geometry/pinhole.h"
#include "core/tracking/counter_rng.h"
#include "core/tracking/latent_map.h"
#include "core/tracking/resampling.h"
#include "core/tracking/view_transition.h"

namespace hgpt {

std::string TrackerKindName(TrackerKind kind) {
  return kind == TrackerKind::kHierarchical ? "hierarchical" : "baseline";
}

bool TrackerOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (num_particles <= 0) return fail("num_particles must be > 0 (got " + std::to_string(num_particles) + ")");
  if (!(latent_noise >= 0.0)) return fail("latent_noise must be >= 0 (got " + std::to_string(latent_noise) + ")");
  if (!(initial_latent_noise >= 0.0))
    return fail("initial_latent_noise must be >= 0 (got " + std::to_string(initial_latent_noise) + ")");
  if (!(view_noise_deg >= 0.0)) return fail("view_noise_deg must be >= 0 (got " + std::to_string(view_noise_deg) + ")");
  if (!(pose_mode_radius >= 0.0) || !std::isfinite(pose_mode_radius))
    return fail("pose_mode_radius must be >= 0 (got " + std::to_string(pose_mode_radius) + ")");
  if (!(pose_refine_radius >= 0.0) || !std::isfinite(pose_refine_radius))
    return fail("pose_refine_radius must be >= 0 (got " + std::to_string(pose_refine_radius) + ")");
  if (!(scale_noise >= 0.0)) return fail("scale_noise must be >= 0 (got " + std::to_string(scale_noise) + ")");
  if (min_points_to_start < 1 || min_points_to_start > kNumTrackedPoints)
    return fail("min_points_to_start must be in [1, 6] (got " + std::to_string(min_points_to_start) + ")");
  if (!(resample_threshold >= 0.0 && resample_threshold <= 1.0))
    return fail("resample_threshold must be in [0, 1] (got " + std::to_string(resample_threshold) + ")");
  if (!(focal_px >= 0.0)) return fail("focal_px must be >= 0 (got " + std::to_string(focal_px) + ")");
  if (principal_point_px && !principal_point_px->allFinite()) return fail("principal_point_px must be finite");
  if (!(assumed_fov_deg >= 0.0 && assumed_fov_deg <= 170.0))
    return fail("assumed_fov_deg must be in [0, 170] (got " + std::to_string(assumed_fov_deg) + ")");
  if (!(initial_view_spread_deg >= 0.0))
    return fail("initial_view_spread_deg must be >= 0 (got " + std::to_string(initial_view_spread_deg) + ")");
  if (!(initial_view.phi_deg >= -90.0 && initial_view.phi_deg <= 90.0))
    return fail("initial_view.phi_deg must be in [-90, 90] (got " + std::to_string(initial_view.phi_deg) + ")");
  if (!(default_scale_px_per_m > 0.0))
    return fail("default_scale_px_per_m must be > 0 (got " + std::to_string(default_scale_px_per_m) + ")");
  if (max_threads < 0) return fail("max_threads must be >= 0 (got " + std::to_string(max_threads) + ")");
  if (!(motion_switch_probability >= 0.0 && motion_switch_probability <= 1.0))
    return fail("motion_switch_probability must be in [0, 1] (got " + std::to_string(motion_switch_probability) + ")");
  std::string sub;
  if (!likelihood.Check(&sub)) return fail("likelihood." + sub);
  if (!(sigma_height_fraction >= 0.0 && sigma_height_fraction <= 0.5))
    return fail("sigma_height_fraction must be in [0, 0.5] (got " + std::to_string(sigma_height_fraction) + ")");
  if (!(sigma_floor_px > 0.0) || !std::isfinite(sigma_floor_px))
    return fail("sigma_floor_px must be > 0 (got " + std::to_string(sigma_floor_px) + ")");
  if (!auto_view.Check(&sub)) return fail("auto_view." + sub);
  if (!motion_cue.Check(&sub)) return fail("motion_cue." + sub);
  if (!view_modes.Check(&sub)) return fail("view_modes." + sub);
  return true;
}

SkeletonPose ReconstructPose(const HierarchicalModelSet& models, const VecX& y_all) {
  return models.skeleton.ForwardKinematics(HeadingFrameFromFeatures(models.skeleton, models.layout, y_all));
}

namespace {

std::string JoinLabels(const std::vector<std::string>& labels) {
  std::string s;
  for (size_t i = 0; i < labels.size(); ++i) s += (i ? ", " : "") + labels[i];
  return s;
}

Extremities3D RelativeExtremities(const SkeletonPose& pose, const ExtremityJoints& joints) {
  const Eigen::Matrix<double, 3, kNumTrackedPoints> p = ExtremityPositions(pose, joints);
  Extremities3D rel;
  for (int j = 0; j < kNumExtremities; ++j) rel.col(j) = p.col(j) - p.col(kPelvisIndex);
  return rel;
}

// Keeps phi in [-90, 90] by reflecting over a pole (which turns theta by 180).
ViewAngles NormalizeView(double theta, double phi) {
  phi = WrapDeg180(phi);
  if (phi > 90.0) {
    phi = 180.0 - phi;
    theta += 180.0;
  } else if (phi < -90.0) {
    phi = -180.0 - phi;
    theta += 180.0;
  }
  return {WrapDeg360(theta), phi};
}

// RMS distance of the visible extremities from the pelvis (or, when it is
// not seen, from their centroid); `points` are relative to the pelvis.
double Extent(const Extremities2D& points, const FrameObservation& obs, bool pelvis_known) {
  Vec2 mean = Vec2::Zero();
  int n = 0;
  for (int j = 0; j < kNumExtremities; ++j) {
    if (obs.visible[j]) {
      mean += points.col(j);
      ++n;
    }
  }
  if (n < 2) return 0.0;
  mean /= n;
  double ss = 0.0;
  for (int j = 0; j < kNumExtremities; ++j) {
    if (obs.visible[j]) ss += (points.col(j) - (pelvis_known ? Vec2::Zero() : mean)).squaredNorm();
  }
  return std::sqrt(ss / n);
}

class ParticleTracker : public Tracker {
 public:
  ParticleTracker(TrackerKind kind, const HierarchicalModelSet& models, const TrackerOptions& options)
      : kind_(kind),
        models_(models),
        options_(options),
        grid_(models.grid_options),
        joints_(FindExtremityJoints(models.skeleton)),
        arena_(options.max_threads > 0 ? options.max_threads : tbb::task_arena::automatic),
        motion_cue_(options.motion_cue, std::vector<Vec3>{}, options.focal_px, options.principal_point_px) {
    ThrowIfInvalid(options_);
    for (int m = 0; m < models.NumMotions(); ++m) {
      const HierarchicalModelSet& motion = models.MotionModels(m);
      if (!options_.fixed_motion.empty() && motion.motion_label != options_.fixed_motion) continue;
      const std::string label = "tracker: motion '" + motion.motion_label + "' of the model set";
      if (motion.full.empty()) throw std::invalid_argument(label + " has no full-body model");
      if (kind_ == TrackerKind::kHierarchical && !motion.Complete())
        throw std::invalid_argument(label + " has " + std::to_string(motion.NumTrainedViews()) +
                                    " trained view models for a grid of " + std::to_string(grid_.Size()) +
                                    " views (an interrupted training? resume it with `hgptrack train --resume`)");
      motions_.push_back(&motion);
      motion_index_.push_back(m);
      starts_.push_back(motion.SequenceStarts());
    }
    if (motions_.empty())
      throw std::invalid_argument("tracker: the model set has no motion '" + options_.fixed_motion + "' (it has " +
                                  JoinLabels(models.MotionLabels()) + ")");
    // Each motion's own speed (docs/design.md 4.1: Motion cue).
    std::vector<Vec3> velocities;
    for (const HierarchicalModelSet* motion : motions_) velocities.push_back(models.fps * MeanTrainingStep(*motion));
    motion_cue_ = MotionCue(options_.motion_cue, std::move(velocities), options_.focal_px, options_.principal_point_px);
    model_fps_ = models.fps;
    const int n = options_.num_particles;
    view_.resize(n);
    view_index_.resize(n);
    // Zeros, not Eigen's uninitialised values: Snapshot() may be called
    // while the filter waits for its first frame.
    x_.assign(n, LatentPoint::Zero());
    x_all_.assign(n, LatentPoint::Zero());
    log_scale_.assign(n, std::log(options_.default_scale_px_per_m));
    // The particles split evenly over the motions at the start.
    motion_.resize(n);
    for (int i = 0; i < n; ++i) motion_[i] = i % NumMotions();
    for (int i = 0; i < n; ++i) view_[i] = options_.initial_view;
    log_w_.resize(n);
    w_.assign(n, 1.0 / n);
    fitted_pelvis_px_.assign(n, std::nullopt);
  }

  TrackerKind kind() const override { return kind_; }
  const TrackerOptions& options() const override { return options_; }

  void Reset() override {
    step_ = 0;
    initialized_ = false;
    have_previous_ = false;
    last_time_ns_.reset();
    model_frames_owed_ = 0.0;
    last_pelvis_px_.reset();
    frame_ray_.reset();
    motion_cue_.Reset();
    body_height_px_ = 0.0;
  }

  ParticleSnapshot Snapshot() const override {
    ParticleSnapshot s;
    s.view = view_;
    s.view_index = view_index_;
    s.x = x_;
    s.x_all = x_all_;
    s.weight = w_;
    for (double ls : log_scale_) s.scale_px_per_m.push_back(std::exp(ls));
    for (int m : motion_) s.motion.push_back(motion_index_[m]);
    return s;
  }

  PoseEstimate Step(const FrameObservation& obs) override {
    // Before the person is seen (an empty scene while a background model
    // learns, a person not yet in view) the filter waits instead of
    // diffusing away from the initial view; the first frame with enough
    // points starts it at step 0, so leading empty frames change nothing.
    if (!initialized_ &&
        obs.NumVisibleExtremities() + (obs.visible[kPelvisIndex] ? 1 : 0) < options_.min_points_to_start)
      return WaitingEstimate(obs);
    const bool pelvis_known = obs.visible[kPelvisIndex] && options_.pelvis_anchor;
    const Vec2 pelvis = obs.points_px[kPelvisIndex];
    const int n = options_.num_particles;
    // docs/design.md: The camera along the ray. Each particle compares the
    // points in the virtual camera along this frame's ray at its elevation.
    frame_ray_ = Rectifying() ? RayOfFrame(obs, options_.focal_px, *options_.principal_point_px) : std::nullopt;
    // docs/design.md: Sigma in body heights. One sigma for every particle of
    // the frame, from the observation alone (not from the particles' S,
    // which would feed back into the weights that estimate it).
    frame_likelihood_ = options_.likelihood;
    if (options_.sigma_height_fraction > 0.0) {
      if (const std::optional<double> h = ObservedBodyHeightPx(obs)) body_height_px_ = *h;
      if (body_height_px_ > 0.0)
        frame_likelihood_.sigma_px = std::max(options_.sigma_floor_px, options_.sigma_height_fraction * body_height_px_);
    }
    // The root step of the training frame nearest to the previous estimate
    // (paper 5.2): shared by every particle.
    RootMotion step_motion;
    const bool move_view = initialized_ && !options_.fixed_view && options_.view_dynamics && have_previous_;
    if (move_view) step_motion = motions_[previous_motion_]->NextStep(previous_nearest_);
    // The camera's distance is along the ray to the pelvis: f / S times the
    // ray's length in the image plane at depth 1 (docs/design.md: The pelvis
    // off the optical axis), from where the pelvis was last seen.
    const double ray_length = RayLengthAtUnitDepth();
    // docs/design.md 4.1: the grid search seeds an automatic start; the
    // motion cue sees every frame the filter runs on. The search runs on
    // motion 0's models (the view does not depend on the motion).
    if (!initialized_ && AutoStart())
      search_ = SearchGridViews(*motions_.front(), obs, pelvis_known, frame_likelihood_, options_.auto_view,
                                options_.max_threads, frame_ray_);
    if (UseMotionCue()) motion_cue_.AddObservation(obs);
    const int model_frames = initialized_ ? ModelFramesSinceLast(obs.time_ns) : 0;
    last_time_ns_ = obs.time_ns;
    if (!initialized_) model_frames_run_ = 0;

    arena_.execute([&] {
      ParallelFor(0, n, [&](int i) {
        if (!initialized_) {
          InitParticle(i, obs, pelvis_known);
        } else {
          Propagate(i, move_view ? &step_motion : nullptr, ray_length, model_frames);
        }
        log_w_[i] = Weigh(i, obs, pelvis_known);
      });
    });
    initialized_ = true;
    model_frames_run_ += model_frames;

    PoseEstimate est;
    est.started = true;
    est.frame_index = obs.frame_index;
    est.time_ns = obs.time_ns;
    est.observed_points = obs.NumVisibleExtremities();
    est.log_evidence = NormalizeLogWeights(log_w_, &w_);
    est.ess = EffectiveSampleSize(w_);

    // Eq. 16 in the view-independent full-body latent space: each particle
    // is lifted by its own view's r_V (eq. 24), never averaged across views.
    arena_.execute([&] { ParallelFor(0, n, [&](int i) { x_all_[i] = LiftToFull(i); }); });
    // The motion posterior; the pose is the mean over the particles of the
    // most probable motion (latent spaces of different motions do not mix).
    std::vector<double> posterior(NumMotions(), 0.0);
    for (int i = 0; i < n; ++i) posterior[motion_[i]] += w_[i];
    const int best = static_cast<int>(std::max_element(posterior.begin(), posterior.end()) - posterior.begin());
    LatentPoint mean_x = LatentPoint::Zero();
    double mean_log_s = 0.0;
    for (int i = 0; i < n; ++i) {
      if (motion_[i] == best) mean_x += w_[i] * x_all_[i];
      mean_log_s += w_[i] * log_scale_[i];
    }
    const HierarchicalModelSet& motion = *motions_[best];
    est.x_all = mean_x / posterior[best];
    est.y_all.resize(motion.full.DataDim());
    motion.full.MeanObservation(est.x_all, est.y_all);
    // The view dynamics of the next frame step from the mean pose's nearest
    // training frame, whatever pose is reported.
    const int mean_nearest = motion.NearestTrainingFrameY(est.y_all);
    const double mode_radius = options_.pose_mode_radius * motion.full_mean_step;
    if (mode_radius > 0.0) {
      // docs/design.md: The pose estimate. The reported pose is the heaviest
      // mode of the best motion's particles, not the mean between two gait
      // phases; the filter itself is unchanged.
      std::vector<double> w_best(n, 0.0);
      for (int i = 0; i < n; ++i)
        if (motion_[i] == best) w_best[i] = w_[i];
      est.x_all = HeaviestLatentMode(x_all_, w_best, mode_radius).mean;
      motion.full.MeanObservation(est.x_all, est.y_all);
    }
    // A posterior split between mirror views has its mean between them: the
    // estimate is the heaviest mode's mean (docs/design.md 4.1).
    est.view_modes = ClusterViewModes(view_, w_, options_.view_modes);
    est.view = est.view_modes.front().view;
    est.scale_px_per_m = std::exp(mean_log_s);
    est.pelvis_px = FittedPelvis();
    if (Rectifying()) {
      est.ray_camera_focal_px = options_.focal_px;
      est.ray_camera_principal_point_px = options_.principal_point_px;
    }
    if (kind_ == TrackerKind::kHierarchical && options_.pose_refine_radius > 0.0) {
      est.x_all = RefinePose(motion, est.x_all, est.view, est.scale_px_per_m, obs, pelvis_known);
      motion.full.MeanObservation(est.x_all, est.y_all);
    }
    if (UseMotionCue()) motion_cue_.AddScale(est.scale_px_per_m * ImageScalePerScale());
    est.nearest_training_frame = mode_radius > 0.0 ? motion.NearestTrainingFrameY(est.y_all) : mean_nearest;
    est.motion = motion_index_[best];
    est.motion_posterior = MotionPosteriorOfSet(posterior);
    previous_nearest_ = mean_nearest;
    if (obs.visible[kPelvisIndex]) last_pelvis_px_ = pelvis;
    previous_motion_ = best;
    have_previous_ = true;

    if (est.ess < options_.resample_threshold * n) {
      CounterRng rng(options_.seed, step_, 0, RandomStream::kResample);
      SystematicResample(w_, rng.Uniform(), &indices_);
      Gather();
      w_.assign(n, 1.0 / n);
      est.resampled = true;
    }
    ++step_;
    return est;
  }

 private:
  PoseEstimate WaitingEstimate(const FrameObservation& obs) const {
    PoseEstimate est;
    est.frame_index = obs.frame_index;
    est.time_ns = obs.time_ns;
    const HierarchicalModelSet& motion = *motions_.front();
    est.x_all = motion.full.TrainingLatent(0);
    est.y_all.resize(motion.full.DataDim());
    motion.full.MeanObservation(est.x_all, est.y_all);
    est.motion = motion_index_.front();
    est.motion_posterior = MotionPosteriorOfSet(std::vector<double>(NumMotions(), 1.0 / NumMotions()));
    est.view = options_.initial_view;
    est.scale_px_per_m = options_.default_scale_px_per_m;
    est.ess = options_.num_particles;
    return est;
  }

  int NumMotions() const { return static_cast<int>(motions_.size()); }

  // docs/design.md: Frames at another rate than the models'. The model frames
  // that the time since the last frame spans, rounded, with the remainder
  // carried to the next frame (so 60 fps alternates 1 and 0, 25 fps gives
  // 1, 1, 1, 1, 2); at most kMaxModelFramesPerStep. 1 without the option or a
  // previous time, and for a time that goes backwards.
  static constexpr int kMaxModelFramesPerStep = 10;
  // The chance of an event of chance p per model frame in any of k model
  // frames (p itself at k = 1, so the models' rate keeps its arithmetic).
  static double ChanceInModelFrames(double p, int k) { return k == 1 ? p : 1.0 - std::pow(1.0 - p, k); }
  int ModelFramesSinceLast(int64_t time_ns) {
    if (!options_.dynamics_at_frame_time || !last_time_ns_ || !(model_fps_ > 0.0) || time_ns <= *last_time_ns_)
      return 1;
    model_frames_owed_ += static_cast<double>(time_ns - *last_time_ns_) * 1e-9 * model_fps_;
    // Clamped before the conversion: a gap of hours is not an int's worth of frames.
    const int k = static_cast<int>(std::min<double>(kMaxModelFramesPerStep, std::floor(model_frames_owed_ + 0.5)));
    model_frames_owed_ = std::clamp(model_frames_owed_ - k, -0.5, 0.5);
    return k;
  }

  // The particles' weighted mean of their fitted pelvises (docs/design.md:
  // The fitted pelvis); unset when no particle fitted one.
  std::optional<Vec2> FittedPelvis() const {
    Vec2 sum = Vec2::Zero();
    double weight = 0.0;
    for (size_t i = 0; i < w_.size(); ++i) {
      if (!fitted_pelvis_px_[i]) continue;
      sum += w_[i] * *fitted_pelvis_px_[i];
      weight += w_[i];
    }
    if (!(weight > 0.0)) return std::nullopt;
    return sum / weight;
  }

  bool Rectifying() const {
    return options_.rectify_to_ray && options_.focal_px > 0.0 && options_.principal_point_px.has_value();
  }
  // f / Z of the pelvis (the motion cue's scale) per unit of the particles'
  // S: 1 in the real camera; along the ray S is f over the distance along it,
  // which is the depth times the ray's length (docs/design.md: The camera
  // along the ray).
  double ImageScalePerScale() const {
    if (!Rectifying()) return 1.0;
    return frame_ray_ ? frame_ray_->RayLength() : RayLengthAtUnitDepth();
  }

  // |((u - cx) / f, (v - cy) / f, 1)| of the pelvis last seen: 1 on the
  // optical axis, or without a focal length, a principal point or a pelvis.
  double RayLengthAtUnitDepth() const {
    if (!(options_.focal_px > 0.0) || !options_.principal_point_px || !last_pelvis_px_) return 1.0;
    return FrameRay{options_.focal_px, *options_.principal_point_px, *last_pelvis_px_}.RayLength();
  }

  // The posterior over the tracker's motions as one over all the set's
  // motions (a motion left out by fixed_motion has 0).
  std::vector<double> MotionPosteriorOfSet(const std::vector<double>& posterior) const {
    std::vector<double> out(models_.NumMotions(), 0.0);
    for (int m = 0; m < NumMotions(); ++m) out[motion_index_[m]] = posterior[m];
    return out;
  }

  // The model the particle state x lives in: the view model of motion m
  // (hierarchical) or its full-body model (baseline).
  const GpdmModel& TrackedModel(int m, int view_index) const {
    return kind_ == TrackerKind::kHierarchical ? motions_[m]->views[view_index].gpdm : motions_[m]->full;
  }
  double MeanStep(int m, int view_index) const {
    return kind_ == TrackerKind::kHierarchical ? motions_[m]->views[view_index].mean_step : motions_[m]->full_mean_step;
  }

  // Predicted extremities relative to the pelvis at S = 1 (metres).
  Extremities2D PredictShape(int i) const {
    Extremities2D out;
    if (kind_ == TrackerKind::kHierarchical) {
      Eigen::Matrix<double, 2 * kNumExtremities, 1> y;
      motions_[motion_[i]]->views[view_index_[i]].gpdm.MeanObservation(x_[i], y);
      for (int j = 0; j < kNumExtremities; ++j) out.col(j) = y.segment<2>(2 * j);
      return out;
    }
    return FullBodyShape(*motions_[motion_[i]], x_[i], view_[i]);
  }

  // The full body at latent point x of `motion`'s full-body model: its
  // extremities relative to the pelvis, projected at `view`, at S = 1 (the
  // baseline's prediction, and the refined pose's).
  Extremities2D FullBodyShape(const HierarchicalModelSet& motion, const LatentPoint& x, const ViewAngles& view) const {
    VecX y(motion.full.DataDim());
    motion.full.MeanObservation(x, y);
    const Extremities3D rel = RelativeExtremities(ReconstructPose(models_, y), joints_);
    return ProjectionRows(view) * rel;
  }

  // Eq. 23 for a predicted shape (pixels, relative to the pelvis) against the
  // frame as seen: at the observed pelvis, or where the fit puts it.
  LikelihoodTerm FrameLikelihood(const Extremities2D& pred, const FrameObservation& seen, bool pelvis_known) const {
    return pelvis_known ? EvaluateLikelihood(pred, seen, seen.points_px[kPelvisIndex], frame_likelihood_)
                        : EvaluateLikelihoodFreePelvis(pred, seen, frame_likelihood_);
  }

  bool AutoStart() const { return options_.auto_view.enabled && !options_.fixed_view; }
  bool UseMotionCue() const { return options_.motion_cue.enabled && !options_.fixed_view; }
  // docs/design.md 4.1: after an automatic start eq. 23 is tempered, from
  // 1 / search_sigma_factor^2 at the first frame up to 1 after hold_frames,
  // so that the first frames do not settle on one of two look-alike views.
  double ShapeTemper() const {
    if (!AutoStart() || options_.auto_view.hold_frames == 0) return 1.0;
    const double f = options_.auto_view.search_sigma_factor;
    const double start = 1.0 / (f * f);
    const double progress = std::min(1.0, static_cast<double>(step_) / options_.auto_view.hold_frames);
    return start + (1.0 - start) * progress;
  }

  // A view drawn from the grid search's start distribution, spread over its
  // grid cell; `frame` receives the training frame that explained it best.
  ViewAngles DrawSearchedView(CounterRng& rng, int* frame) const {
    const double u = rng.Uniform();
    const int v = std::min<int>(static_cast<int>(search_.cdf.size()) - 1,
                                static_cast<int>(std::lower_bound(search_.cdf.begin(), search_.cdf.end(), u) -
                                                 search_.cdf.begin()));
    *frame = search_.best_frame[v];
    const ViewAngles g = grid_.View(v);
    const ViewGridOptions& go = grid_.options();
    const double theta = g.theta_deg + go.theta_step_deg * (rng.Uniform() - 0.5);
    const double phi = std::clamp(g.phi_deg + go.phi_step_deg * (rng.Uniform() - 0.5), go.phi_min_deg, go.phi_max_deg);
    return NormalizeView(theta, phi);
  }

  void InitParticle(int i, const FrameObservation& obs, bool pelvis_known) {
    CounterRng rng(options_.seed, step_, i, RandomStream::kInit);
    int searched_frame = -1;
    if (AutoStart()) {
      view_[i] = DrawSearchedView(rng, &searched_frame);
    } else if (options_.fixed_view) {
      view_[i] = options_.initial_view;
    } else {
      const double s = options_.initial_view_spread_deg;
      view_[i] = NormalizeView(options_.initial_view.theta_deg + s * rng.Normal(),
                               options_.initial_view.phi_deg + s * rng.Normal());
    }
    view_index_[i] = kind_ == TrackerKind::kHierarchical ? grid_.Nearest(view_[i]) : 0;
    const GpdmModel& model = TrackedModel(motion_[i], view_index_[i]);
    // The searched frame is one of motion 0's (the search's models).
    const int frame = motion_[i] == 0 && searched_frame >= 0 && searched_frame < model.NumFrames()
                          ? searched_frame
                          : std::min(model.NumFrames() - 1, static_cast<int>(rng.Uniform() * model.NumFrames()));
    const double sx = options_.initial_latent_noise * MeanStep(motion_[i], view_index_[i]);
    x_[i] = model.TrainingLatent(frame) + sx * LatentPoint(rng.Normal(), rng.Normal(), rng.Normal());
    // S from the observed body extent against this particle's shape.
    const FrameObservation seen = SeenByParticle(i, obs);
    Extremities2D observed_rel;
    for (int j = 0; j < kNumExtremities; ++j)
      observed_rel.col(j) = seen.points_px[j] - (pelvis_known ? seen.points_px[kPelvisIndex] : Vec2::Zero());
    const double obs_extent = Extent(observed_rel, seen, pelvis_known);
    const double model_extent = Extent(PredictShape(i), seen, pelvis_known);
    const double s0 = (obs_extent > 0.0 && model_extent > 1e-9) ? obs_extent / model_extent
                                                                 : options_.default_scale_px_per_m;
    log_scale_[i] = std::log(s0) + 0.1 * rng.Normal();
  }

  // One video frame of the particle's dynamics, spanning `model_frames`
  // model frames (>= 0; 0: the particle stays as it is): the mean dynamics
  // that many times, the random walks' noise scaled by its square root.
  void Propagate(int i, const RootMotion* step_motion, double ray_length, int model_frames) {
    if (model_frames <= 0) return;
    const double noise = std::sqrt(static_cast<double>(model_frames));
    CounterRng rv(options_.seed, step_, i, RandomStream::kView);
    CounterRng rx(options_.seed, step_, i, RandomStream::kLatent);
    CounterRng rs(options_.seed, step_, i, RandomStream::kScale);
    log_scale_[i] += noise * options_.scale_noise * rs.Normal();
    if (!options_.fixed_view) {
      ViewAngles v = view_[i];
      if (step_motion != nullptr) {
        // Along the ray S is already f over the distance along it.
        const double distance = options_.focal_px > 0.0 ? (Rectifying() ? 1.0 : ray_length) * options_.focal_px /
                                                              std::exp(log_scale_[i])
                                                        : 0.0;
        for (int k = 0; k < model_frames; ++k) v = PredictViewAfterStep(v, *step_motion, distance);
      }
      const double s = noise * options_.view_noise_deg;
      v = NormalizeView(v.theta_deg + s * rv.Normal(), v.phi_deg + s * rv.Normal());
      if (AutoStart() && model_frames_run_ + model_frames < options_.auto_view.hold_frames) {
        // docs/design.md 4.1: keep both mirrors alive until the motion cue
        // decides. The hold and the chance are per model frame.
        CounterRng rj(options_.seed, step_, i, RandomStream::kViewJump);
        const double jump = ChanceInModelFrames(options_.auto_view.mirror_jump_probability, model_frames);
        if (rj.Uniform() < jump) v = LeftRightMirror(v);
        // docs/design.md: The elevation prior. A camera below the floor has a
        // front/back mirror above it that fits alike: the prior prefers it,
        // and the jump lets a population that settled below reach it.
        const AutoViewOptions& av = options_.auto_view;
        if (av.elevation_sigma_deg > 0.0 && v.phi_deg < av.elevation_floor_deg && rj.Uniform() < jump)
          v = FrontBackMirror(v);
      }
      if (AutoStart()) {
        // No prior holds phi: keep it within the grid's range (half a step
        // beyond), where the view models give it a meaning.
        const ViewGridOptions& go = grid_.options();
        v.phi_deg = std::clamp(v.phi_deg, std::max(-90.0, go.phi_min_deg - 0.5 * go.phi_step_deg),
                               std::min(90.0, go.phi_max_deg + 0.5 * go.phi_step_deg));
      }
      view_[i] = v;
      if (kind_ == TrackerKind::kHierarchical) {
        const int new_index = grid_.Nearest(v);
        if (new_index != view_index_[i]) {
          // A different view model: carry the latent point through the
          // shared training frames (docs/design.md 4).
          const HierarchicalModelSet& motion = *motions_[motion_[i]];
          x_[i] = MapLatentBetweenModels(x_[i], motion.views[view_index_[i]].gpdm.latent(),
                                         motion.views[new_index].gpdm.latent(), starts_[motion_[i]]);
          view_index_[i] = new_index;
        }
      }
    }
    if (NumMotions() > 1) SwitchMotion(i, model_frames);
    const GpdmModel& model = TrackedModel(motion_[i], view_index_[i]);
    const double sx = noise * options_.latent_noise * MeanStep(motion_[i], view_index_[i]);
    // Eq. 19 plus transition noise (eq. 17), once per model frame.
    LatentPoint x = x_[i];
    for (int k = 0; k < model_frames; ++k) x = model.MeanDynamics(x);
    x_[i] = x + sx * LatentPoint(rx.Normal(), rx.Normal(), rx.Normal());
  }

  // The frame as particle i compares it: in the virtual camera along the
  // frame's ray at the particle's elevation (also returned in *camera), else
  // as observed.
  FrameObservation SeenByParticle(int i, const FrameObservation& obs, std::optional<RayCamera>* camera = nullptr) const {
    if (!frame_ray_) return obs;
    const RayCamera c = frame_ray_->CameraAt(view_[i].phi_deg);
    if (camera != nullptr) *camera = c;
    return SeenBy(obs, c);
  }

  // Also keeps where the particle's fit puts the pelvis in the image
  // (fitted_pelvis_px_[i]; each particle writes its own slot).
  double Weigh(int i, const FrameObservation& obs, bool pelvis_known) {
    const Extremities2D pred = std::exp(log_scale_[i]) * PredictShape(i);
    std::optional<RayCamera> camera;
    const FrameObservation seen = SeenByParticle(i, obs, &camera);
    const LikelihoodTerm t = FrameLikelihood(pred, seen, pelvis_known);
    fitted_pelvis_px_[i].reset();
    if (t.pelvis_px && t.num_points > 0) {
      Vec2 px = *t.pelvis_px;
      if (!camera || camera->FromVirtual(*t.pelvis_px, &px)) fitted_pelvis_px_[i] = px;
    }
    const double image_scale = std::exp(log_scale_[i]) * ImageScalePerScale();
    return ShapeTemper() * t.log_likelihood +
           (UseMotionCue() ? motion_cue_.LogFactor(view_[i], image_scale, motion_[i]) : 0.0) +
           (AutoStart() ? ElevationLogPrior(options_.auto_view, view_[i]) : 0.0);
  }

  // docs/design.md: The refined pose. A compass search from the lifted
  // estimate x0 for the minimum of -eq. 23 (the full body's extremities at
  // the estimate's view and scale) + |x - x0|^2 / (2 r^2), r the refine
  // radius: each step tries +-delta along the three latent axes and moves to
  // the best that improves; delta halves when none does, from one mean
  // training step down to an eighth of it. Deterministic.
  LatentPoint RefinePose(const HierarchicalModelSet& motion, const LatentPoint& x0, const ViewAngles& view,
                         double scale, const FrameObservation& obs, bool pelvis_known) const {
    const FrameObservation seen = frame_ray_ ? SeenBy(obs, frame_ray_->CameraAt(view.phi_deg)) : obs;
    const double r = options_.pose_refine_radius * motion.full_mean_step;
    const auto energy = [&](const LatentPoint& x) {
      const Extremities2D pred = scale * FullBodyShape(motion, x, view);
      return -FrameLikelihood(pred, seen, pelvis_known).log_likelihood + (x - x0).squaredNorm() / (2.0 * r * r);
    };
    LatentPoint x = x0;
    double e = energy(x);
    double delta = motion.full_mean_step;
    const double min_delta = motion.full_mean_step / 8.0;
    for (int evaluations = 0; delta >= min_delta && evaluations < 60;) {
      LatentPoint best = x;
      double best_e = e;
      for (int k = 0; k < 3; ++k) {
        for (const double sign : {1.0, -1.0}) {
          LatentPoint c = x;
          c[k] += sign * delta;
          const double ec = energy(c);
          ++evaluations;
          if (ec < best_e) {
            best_e = ec;
            best = c;
          }
        }
      }
      if (best_e < e) {
        x = best;
        e = best_e;
      } else {
        delta *= 0.5;
      }
    }
    return x;
  }

  LatentPoint LiftToFull(int i) const {
    return kind_ == TrackerKind::kHierarchical ? motions_[motion_[i]]->views[view_index_[i]].lift.PredictMean(x_[i])
                                               : x_[i];
  }

  // With probability motion_switch_probability per model frame the particle
  // takes another motion (uniformly among the others): its full-body pose (from the last
  // lift, x_all) picks the other motion's nearest training frame by y_all,
  // and the particle continues from that frame's latent point in the same
  // view (docs/design.md: Several motions).
  // `model_frames` (>= 1) model frames in this video frame: the chance of a
  // switch in any of them.
  void SwitchMotion(int i, int model_frames) {
    CounterRng rng(options_.seed, step_, i, RandomStream::kMotion);
    if (!(rng.Uniform() < ChanceInModelFrames(options_.motion_switch_probability, model_frames))) return;
    const int from = motion_[i];
    int to = static_cast<int>(rng.Uniform() * (NumMotions() - 1));
    to = std::min(to, NumMotions() - 2);
    if (to >= from) ++to;
    VecX y(motions_[from]->full.DataDim());
    motions_[from]->full.MeanObservation(x_all_[i], y);
    const int frame = motions_[to]->NearestTrainingFrameY(y);
    motion_[i] = to;
    x_[i] = TrackedModel(to, view_index_[i]).TrainingLatent(frame);
  }

  void Gather() {
    const int n = options_.num_particles;
    std::vector<ViewAngles> v(n);
    std::vector<int> vi(n);
    std::vector<LatentPoint> x(n), xa(n);
    std::vector<double> ls(n);
    std::vector<int> mo(n);
    for (int k = 0; k < n; ++k) {
      const int s = indices_[k];
      mo[k] = motion_[s];
      v[k] = view_[s];
      vi[k] = view_index_[s];
      x[k] = x_[s];
      xa[k] = x_all_[s];
      ls[k] = log_scale_[s];
    }
    view_.swap(v);
    view_index_.swap(vi);
    x_.swap(x);
    x_all_.swap(xa);
    log_scale_.swap(ls);
    motion_.swap(mo);
  }

  TrackerKind kind_;
  const HierarchicalModelSet& models_;
  TrackerOptions options_;
  ViewGrid grid_;
  ExtremityJoints joints_;
  // The motions the particles may take (all, or options.fixed_motion), their
  // index in the set and their sequence starts.
  std::vector<const HierarchicalModelSet*> motions_;
  std::vector<int> motion_index_;
  std::vector<std::vector<int>> starts_;
  tbb::task_arena arena_;

  uint64_t step_ = 0;
  bool initialized_ = false;
  bool have_previous_ = false;
  double model_fps_ = 0.0;
  std::optional<int64_t> last_time_ns_;  // of the last frame the filter ran on
  double model_frames_owed_ = 0.0;       // the rounding's remainder, in [-0.5, 0.5]
  int64_t model_frames_run_ = 0;          // model frames stepped since the filter started
  int previous_nearest_ = 0;
  int previous_motion_ = 0;
  std::optional<Vec2> last_pelvis_px_;  // the newest observed pelvis
  std::optional<FrameRay> frame_ray_;   // this frame's ray (rectify_to_ray), set before the particle loops
  std::vector<std::optional<Vec2>> fitted_pelvis_px_;  // per particle, this frame (Weigh)

  std::vector<ViewAngles> view_;
  std::vector<int> view_index_;
  std::vector<LatentPoint> x_;
  std::vector<LatentPoint> x_all_;
  std::vector<double> log_scale_;
  std::vector<int> motion_;  // index into motions_
  std::vector<double> log_w_;
  std::vector<double> w_;
  std::vector<int> indices_;
  ViewSearchResult search_;  // the automatic start's grid search (first frame)
  MotionCue motion_cue_;
  LikelihoodOptions frame_likelihood_;  // options_.likelihood with this frame's sigma
  double body_height_px_ = 0.0;         // the last observed body height (sigma_height_fraction)
};

}  // namespace

Extremities3D ReconstructExtremities(const HierarchicalModelSet& models, const VecX& y_all) {
  return RelativeExtremities(ReconstructPose(models, y_all), FindExtremityJoints(models.skeleton));
}

std::unique_ptr<Tracker> MakeTracker(TrackerKind kind, const HierarchicalModelSet& models,
                                     const TrackerOptions& options) {
  return std::make_unique<ParticleTracker>(kind, models, options);
}

double ImageScalePxPerM(const PoseEstimate& estimate, const Vec2& pelvis_px) {
  if (!(estimate.ray_camera_focal_px > 0.0) || !estimate.ray_camera_principal_point_px) return estimate.scale_px_per_m;
  const FrameRay ray{estimate.ray_camera_focal_px, *estimate.ray_camera_principal_point_px, pelvis_px};
  return estimate.scale_px_per_m * ray.RayLength();
}

double EffectiveFocalPx(const TrackerOptions& options, int image_width) {
  if (options.focal_px > 0.0) return options.focal_px;
  if (options.assumed_fov_deg <= 0.0 || image_width <= 0) return 0.0;
  return 0.5 * image_width / std::tan(0.5 * options.assumed_fov_deg * M_PI / 180.0);
}

TrackerOptions ForImageSize(TrackerOptions options, int image_width, int image_height) {
  options.focal_px = EffectiveFocalPx(options, image_width);
  if (!options.principal_point_px && image_width > 0 && image_height > 0)
    options.principal_point_px = ImageCentrePx(image_width, image_height);
  return options;
}

}  // namespace hgpt
