#include "core/tracking/view_prior.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/check_option.h"
#include "core/common/parallel_for.h"
#include "core/geometry/pinhole.h"
#include "core/mocap/features.h"

namespace hgpt {

bool AutoViewOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (!(search_sigma_factor >= 1.0))
    return fail("search_sigma_factor must be >= 1 (got " + std::to_string(search_sigma_factor) + ")");
  if (!(uniform_fraction >= 0.0 && uniform_fraction <= 1.0))
    return fail("uniform_fraction must be in [0, 1] (got " + std::to_string(uniform_fraction) + ")");
  if (hold_frames < 0) return fail("hold_frames must be >= 0 (got " + std::to_string(hold_frames) + ")");
  if (!(mirror_jump_probability >= 0.0 && mirror_jump_probability <= 1.0))
    return fail("mirror_jump_probability must be in [0, 1] (got " + std::to_string(mirror_jump_probability) + ")");
  if (!(elevation_floor_deg >= -90.0 && elevation_floor_deg <= 90.0))
    return fail("elevation_floor_deg must be in [-90, 90] (got " + std::to_string(elevation_floor_deg) + ")");
  if (!(elevation_sigma_deg >= 0.0) || !std::isfinite(elevation_sigma_deg))
    return fail("elevation_sigma_deg must be >= 0 (got " + std::to_string(elevation_sigma_deg) + ")");
  return true;
}

double ElevationLogPrior(const AutoViewOptions& options, const ViewAngles& view) {
  if (!(options.elevation_sigma_deg > 0.0) || view.phi_deg >= options.elevation_floor_deg) return 0.0;
  const double z = (options.elevation_floor_deg - view.phi_deg) / options.elevation_sigma_deg;
  return -0.5 * z * z;
}

bool MotionCueOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (!(window_s > 0.0)) return fail("window_s must be > 0 (got " + std::to_string(window_s) + ")");
  if (!(lateral_sigma > 0.0)) return fail("lateral_sigma must be > 0 (got " + std::to_string(lateral_sigma) + ")");
  if (!(depth_sigma > 0.0)) return fail("depth_sigma must be > 0 (got " + std::to_string(depth_sigma) + ")");
  if (!(vertical_sigma >= 0.0) || !std::isfinite(vertical_sigma))
    return fail("vertical_sigma must be >= 0 (got " + std::to_string(vertical_sigma) + ")");
  if (!(nominal_distance_m > 0.0))
    return fail("nominal_distance_m must be > 0 (got " + std::to_string(nominal_distance_m) + ")");
  if (!(speed_ratio_max >= 1.0))
    return fail("speed_ratio_max must be >= 1 (got " + std::to_string(speed_ratio_max) + ")");
  if (!(min_speed >= 0.0 && min_speed < 1.0))
    return fail("min_speed must be in [0, 1) (got " + std::to_string(min_speed) + ")");
  return true;
}

namespace {

// The least-squares scale of `shape` onto the observed points (relative to
// the pelvis when it is known, else both centred on their visible mean).
double FitScale(const Extremities2D& shape, const FrameObservation& obs, bool pelvis_known) {
  Vec2 obs_mean = Vec2::Zero(), shape_mean = Vec2::Zero();
  int n = 0;
  for (int j = 0; j < kNumExtremities; ++j) {
    if (!obs.visible[j]) continue;
    obs_mean += obs.points_px[j];
    shape_mean += shape.col(j);
    ++n;
  }
  if (n == 0) return 0.0;
  if (pelvis_known) {
    obs_mean = obs.points_px[kPelvisIndex];
    shape_mean = Vec2::Zero();
  } else {
    obs_mean /= n;
    shape_mean /= n;
  }
  double num = 0.0, den = 0.0;
  for (int j = 0; j < kNumExtremities; ++j) {
    if (!obs.visible[j]) continue;
    const Vec2 a = obs.points_px[j] - obs_mean, b = shape.col(j) - shape_mean;
    num += a.dot(b);
    den += b.squaredNorm();
  }
  return den > 1e-12 ? num / den : 0.0;
}

}  // namespace

ViewSearchResult SearchGridViews(const HierarchicalModelSet& models, const FrameObservation& obs, bool pelvis_known,
                                 const LikelihoodOptions& likelihood, const AutoViewOptions& options,
                                 int max_threads, const std::optional<FrameRay>& ray) {
  const ViewGrid grid = models.grid();
  const int nv = grid.Size();
  ViewSearchResult r;
  r.log_score.assign(nv, 0.0);
  r.best_frame.assign(nv, 0);
  r.best_scale.assign(nv, 0.0);
  LikelihoodOptions tempered = likelihood;
  tempered.sigma_px *= options.search_sigma_factor;
  if (obs.NumVisibleExtremities() >= 2) {
    tbb::task_arena arena(max_threads > 0 ? max_threads : tbb::task_arena::automatic);
    arena.execute([&] {
      ParallelFor(0, nv, [&](int v) {
        const MatX proj = ProjectExtremities(models.extremities, grid.View(v), 1.0);
        const FrameObservation seen = ray ? SeenBy(obs, ray->CameraAt(grid.View(v).phi_deg)) : obs;
        double best = -std::numeric_limits<double>::infinity();
        for (int k = 0; k < proj.rows(); ++k) {
          Extremities2D shape;
          for (int j = 0; j < kNumExtremities; ++j) shape.col(j) = Vec2(proj(k, 2 * j), proj(k, 2 * j + 1));
          const double s = FitScale(shape, seen, pelvis_known);
          if (!(s > 0.0)) continue;
          const Extremities2D pred = s * shape;
          const LikelihoodTerm t = pelvis_known
                                       ? EvaluateLikelihood(pred, seen, seen.points_px[kPelvisIndex], tempered)
                                       : EvaluateLikelihoodFreePelvis(pred, seen, tempered);
          if (t.log_likelihood > best) {
            best = t.log_likelihood;
            r.best_frame[v] = k;
            r.best_scale[v] = s;
          }
        }
        // No positive scale anywhere (degenerate points): the view scores as badly as it can.
        r.log_score[v] = std::isfinite(best) ? best : -1e300;
      });
    });
  }
  // The start distribution, computed serially (docs/conventions.md: TBB and determinism).
  const double top = *std::max_element(r.log_score.begin(), r.log_score.end());
  std::vector<double> p(nv);
  double sum = 0.0;
  for (int v = 0; v < nv; ++v) sum += (p[v] = std::exp(r.log_score[v] - top));
  r.cdf.resize(nv);
  double acc = 0.0;
  for (int v = 0; v < nv; ++v) {
    acc += (1.0 - options.uniform_fraction) * p[v] / sum + options.uniform_fraction / nv;
    r.cdf[v] = acc;
  }
  for (double& c : r.cdf) c /= acc;
  r.cdf.back() = 1.0;
  return r;
}

ViewAngles FrontBackMirror(const ViewAngles& view) {
  return {WrapDeg360(180.0 - view.theta_deg), -view.phi_deg};
}

ViewAngles LeftRightMirror(const ViewAngles& view) { return {WrapDeg360(360.0 - view.theta_deg), view.phi_deg}; }

Vec3 MeanTrainingStep(const HierarchicalModelSet& models) {
  std::vector<bool> start(models.root.size(), false);
  for (int s : models.SequenceStarts())
    if (s >= 0 && s < static_cast<int>(start.size())) start[s] = true;
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (size_t k = 0; k < models.root.size(); ++k) {
    if (start[k]) continue;  // its step is 0 by definition
    sum += Vec3(models.root[k].d_ground_m.x(), 0.0, models.root[k].d_ground_m.y());
    ++n;
  }
  return n > 0 ? Vec3(sum / n) : Vec3::Zero();
}

double LeastSquaresSlope(const std::vector<Vec2>& samples) { return FitSlope(samples).slope; }

SlopeFit FitSlope(const std::vector<Vec2>& samples) {
  SlopeFit fit;
  fit.std_error = std::numeric_limits<double>::infinity();
  const size_t n = samples.size();
  if (n < 2) return fit;
  double mx = 0.0, my = 0.0;
  for (const Vec2& s : samples) {
    mx += s.x();
    my += s.y();
  }
  mx /= n;
  my /= n;
  double sxy = 0.0, sxx = 0.0;
  for (const Vec2& s : samples) {
    sxy += (s.x() - mx) * (s.y() - my);
    sxx += (s.x() - mx) * (s.x() - mx);
  }
  if (!(sxx > 0.0)) return fit;
  fit.slope = sxy / sxx;
  if (n < 3) return fit;
  double rss = 0.0;
  for (const Vec2& s : samples) {
    const double r = s.y() - my - fit.slope * (s.x() - mx);
    rss += r * r;
  }
  fit.std_error = std::sqrt(rss / static_cast<double>(n - 2) / sxx);
  return fit;
}

namespace {

// docs/design.md: The vertical rate. The image length of a short vertical
// segment at the pelvis (the head-to-pelvis distance the cue observes) is
// (f / Z) |U_xy - n U_z| per metre, with U the world's up in the camera's
// frame and n the pelvis's normalised image place. Its log rate times Z is
// the depth rate plus the change of foreshortening as the ray turns,
// dn/dt = (lateral, vertical) / Z.
double TorsoRate(const Vec3& up_in_camera, const Vec2& n, double lateral, double vertical, double depth) {
  const Vec2 w = up_in_camera.head<2>() - n * up_in_camera.z();
  const double w2 = w.squaredNorm();
  if (!(w2 > 1e-12)) return depth;  // looking straight down: the segment has no length
  return depth - up_in_camera.z() * w.dot(Vec2(lateral, vertical)) / w2;
}

}  // namespace

ImageRates PredictImageRates(const ViewAngles& view, const Vec3& velocity_m_per_s,
                             const std::optional<Vec2>& off_axis) {
  // The velocity in the view's own camera frame: right, down, away from the
  // camera along the ray (ProjectionRows).
  const Mat23 rows = ProjectionRows(view);
  const double right = rows.row(0).dot(velocity_m_per_s);
  const double down = rows.row(1).dot(velocity_m_per_s);
  if (!off_axis) {
    // Weak perspective: the view's own frame is the camera's, the pelvis on its axis.
    const double depth = ViewDirection(view).dot(velocity_m_per_s);
    const Vec3 world_up = Vec3::UnitY();
    const Vec3 up(rows.row(0).dot(world_up), rows.row(1).dot(world_up), -ViewDirection(view).dot(world_up));
    return {right, depth, down, TorsoRate(up, Vec2::Zero(), right, down, depth)};
  }
  const double away = -ViewDirection(view).dot(velocity_m_per_s);
  // docs/design.md: The pelvis off the optical axis. The ray to the pelvis in
  // the camera's frame (x right, y down, z forward), and the world's up of a
  // level camera at the view's elevation seen from the pelvis.
  const Vec3 ray = Vec3(off_axis->x(), off_axis->y(), 1.0).normalized();
  const Vec3 up = LevelCameraUp(ray, view.phi_deg);
  const Vec3 right_axis = ray.cross(up).normalized();
  const Vec3 down_axis = ray.cross(right_axis);
  const Vec3 v = right * right_axis + down * down_axis + away * ray;
  // u = cx + f X / Z: du/dt = (f / Z) (dX/dt - x_n dZ/dt), the same in v;
  // S ~ 1 / Z.
  const double lateral = v.x() - off_axis->x() * v.z(), vertical = v.y() - off_axis->y() * v.z();
  return {lateral, -v.z(), vertical, TorsoRate(up, *off_axis, lateral, vertical, -v.z())};
}

MotionCue::MotionCue(const MotionCueOptions& options, std::vector<Vec3> velocities_m_per_s, double focal_px,
                     std::optional<Vec2> principal_point_px)
    : options_(options),
      step_m_(std::move(velocities_m_per_s)),
      focal_px_(focal_px),
      principal_point_px_(principal_point_px) {
  for (const Vec3& v : step_m_) {
    speed_m_.push_back(v.norm());
    if (speed_m_.back() > 0.0 && (min_speed_m_ == 0.0 || speed_m_.back() < min_speed_m_))
      min_speed_m_ = speed_m_.back();
  }
}

void MotionCue::Reset() {
  pelvis_.clear();
  pelvis_v_.clear();
  log_s_.clear();
  u_rate_ = v_rate_ = log_s_rate_ = 0.0;
  u_se_ = v_se_ = log_s_se_ = 0.0;
  scale_px_per_m_ = 0.0;
  off_axis_.reset();
  active_ = false;
}

void MotionCue::AddObservation(const FrameObservation& obs) {
  const double t = static_cast<double>(obs.time_ns) * 1e-9;
  if (obs.visible[kPelvisIndex]) {
    pelvis_.emplace_back(t, obs.points_px[kPelvisIndex].x());
    pelvis_v_.emplace_back(t, obs.points_px[kPelvisIndex].y());
    if (focal_px_ > 0.0 && principal_point_px_)
      off_axis_ = (obs.points_px[kPelvisIndex] - *principal_point_px_) / focal_px_;
    // The head-to-pelvis distance follows S and hardly moves with the gait.
    // The filter's own S does not serve: while its posterior is split between
    // views, its mean jumps as the weights shift (a walker approaching a
    // camera at phi = 30 deg had S fall 91 -> 86 px/m over 12 frames while
    // the body grew).
    const double torso_px = (obs.points_px[kHeadIndex] - obs.points_px[kPelvisIndex]).norm();
    if (obs.visible[kHeadIndex] && torso_px > 1.0) log_s_.emplace_back(t, std::log(torso_px));
  }
  Update();
}

void MotionCue::AddScale(double scale_px_per_m) {
  if (scale_px_per_m > 0.0) scale_px_per_m_ = scale_px_per_m;
  Update();
}

void MotionCue::Update() {
  // Keep only the samples inside the window that ends at the newest one.
  auto trim = [this](std::vector<Vec2>* s) {
    if (s->empty()) return;
    const double newest = s->back().x();
    s->erase(std::remove_if(s->begin(), s->end(),
                            [&](const Vec2& p) { return p.x() <= newest - options_.window_s - 1e-9; }),
             s->end());
  };
  trim(&pelvis_);
  trim(&pelvis_v_);
  trim(&log_s_);
  const size_t need = 4;
  active_ = false;
  if (pelvis_.size() < need || log_s_.size() < need || !(min_speed_m_ > 0.0)) return;
  const SlopeFit u = FitSlope(pelvis_), v = FitSlope(pelvis_v_), log_s = FitSlope(log_s_);
  u_rate_ = u.slope;
  v_rate_ = v.slope;
  log_s_rate_ = log_s.slope;
  u_se_ = u.std_error;
  v_se_ = v.std_error;
  log_s_se_ = log_s.std_error;
  // Observed speed against the slowest motion's training speed at the
  // current scale: a person slower than that is standing or turning.
  if (!(scale_px_per_m_ > 0.0)) return;
  const double s = scale_px_per_m_;
  const double distance = focal_px_ > 0.0 ? focal_px_ / s : options_.nominal_distance_m;
  const double lateral = u_rate_ / (s * min_speed_m_), depth = log_s_rate_ * distance / min_speed_m_;
  const double vertical = options_.vertical_sigma > 0.0 ? v_rate_ / (s * min_speed_m_) : 0.0;
  active_ = std::sqrt(lateral * lateral + depth * depth + vertical * vertical) >= options_.min_speed;
}

double MotionCue::LogFactor(const ViewAngles& view, double scale_px_per_m, int motion) const {
  if (motion < 0 || motion >= static_cast<int>(step_m_.size()))
    throw std::out_of_range("MotionCue::LogFactor: motion " + std::to_string(motion) + " of " +
                            std::to_string(step_m_.size()));
  if (!active_ || !(scale_px_per_m > 0.0) || !(speed_m_[static_cast<size_t>(motion)] > 0.0)) return 0.0;
  // Every rate is in units of the slowest motion's training speed, the unit
  // of the sigmas: the image noise does not grow with a motion's speed. The
  // prediction is the particle's own motion's velocity: for a straight walk
  // (-sin theta, cos theta cos phi) times its speed in those units.
  const Vec3& step = step_m_[static_cast<size_t>(motion)];
  const double distance = focal_px_ > 0.0 ? focal_px_ / scale_px_per_m : options_.nominal_distance_m;
  // The pelvis where it is in the image with a camera model, else on the axis.
  const ImageRates rates = PredictImageRates(view, step, off_axis_);
  // Observed and predicted rates with their weights: lateral, depth, vertical.
  const double pred[3] = {rates.lateral / min_speed_m_, rates.torso / min_speed_m_, rates.vertical / min_speed_m_};
  const double seen[3] = {u_rate_ / (scale_px_per_m * min_speed_m_), log_s_rate_ * distance / min_speed_m_,
                          v_rate_ / (scale_px_per_m * min_speed_m_)};
  // docs/design.md: The rates' own noise. Each rate's standard error, in the
  // units of `seen`, adds to its sigma; a rate left out (sigma 0) stays out.
  const double se[3] = {u_se_ / (scale_px_per_m * min_speed_m_), log_s_se_ * distance / min_speed_m_,
                        v_se_ / (scale_px_per_m * min_speed_m_)};
  const double sigma[3] = {options_.lateral_sigma, options_.depth_sigma, options_.vertical_sigma};
  double w[3];
  for (int i = 0; i < 3; ++i) {
    const double noise = options_.slope_noise ? se[i] * se[i] : 0.0;
    w[i] = sigma[i] > 0.0 ? 1.0 / (sigma[i] * sigma[i] + noise) : 0.0;
  }
  // The person's own speed: the best ratio to the motion's training speed, within bounds.
  double num = 0.0, den = 0.0;
  for (int i = 0; i < 3; ++i) {
    num += w[i] * seen[i] * pred[i];
    den += w[i] * pred[i] * pred[i];
  }
  const double a = std::clamp(den > 1e-12 ? num / den : 1.0, 1.0 / options_.speed_ratio_max, options_.speed_ratio_max);
  double chi2 = 0.0;
  for (int i = 0; i < 3; ++i) chi2 += w[i] * (seen[i] - a * pred[i]) * (seen[i] - a * pred[i]);
  return -0.5 * chi2;
}

}  // namespace hgpt
