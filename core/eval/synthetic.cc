#include "core/eval/synthetic.h"
#include "core/common/check_option.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/common/error.h"
#include "core/mocap/extremities.h"
#include "core/tracking/counter_rng.h"

namespace hgpt {

bool SyntheticOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (!(scale_px_per_m > 0)) return fail("scale_px_per_m must be > 0 (got " + std::to_string(scale_px_per_m) + ")");
  if (!(distance_m > 0)) return fail("distance_m must be > 0 (got " + std::to_string(distance_m) + ")");
  if (!(focal_px > 0)) return fail("focal_px must be > 0 (got " + std::to_string(focal_px) + ")");
  if (image_width <= 0 || image_height <= 0) return fail("image size must be > 0");
  if (!(noise_px >= 0)) return fail("noise_px must be >= 0 (got " + std::to_string(noise_px) + ")");
  if (!(drop_fraction >= 0 && drop_fraction <= 1))
    return fail("drop_fraction must be in [0, 1] (got " + std::to_string(drop_fraction) + ")");
  if (!(view.phi_deg > -90 && view.phi_deg < 90)) return fail("view.phi_deg must be in (-90, 90)");
  return true;
}

namespace {

Mat3 RotY(double deg) { return Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitY()).toRotationMatrix(); }

// Adds a steady turn to a motion: heading grows by rate * t and the ground
// path bends with it, so the body really walks a curve.
Motion AddTurn(const Motion& motion, double rate_deg_per_s) {
  if (rate_deg_per_s == 0.0) return motion;
  const FeatureSet f = ExtractFeatures(motion);
  Motion out = motion;
  Vec3 pos = f.root[0].position_m;
  for (int n = 0; n < motion.NumFrames(); ++n) {
    const double extra = rate_deg_per_s * n / motion.fps;
    if (n > 0) {
      Vec3 d = f.root[n].position_m - f.root[n - 1].position_m;
      d = RotY(extra) * d;
      pos += d;
    }
    out.frames.row(n) = FrameFromFeatures(motion.skeleton, f, f.y_all.row(n).transpose(),
                                          f.root[n].heading_deg + extra, pos)
                            .transpose();
  }
  return out;
}

}  // namespace

SyntheticClip MakeSyntheticClip(const Motion& motion, int first, int count, const SyntheticOptions& options) {
  ThrowIfInvalid(options);
  if (first < 0 || count <= 0 || first + count > motion.NumFrames())
    throw std::invalid_argument("MakeSyntheticClip: frames [" + std::to_string(first) + ", " +
                                std::to_string(first + count) + ") outside the motion's " +
                                std::to_string(motion.NumFrames()));
  SyntheticClip clip;
  Motion part = motion;
  part.frames = motion.frames.middleRows(first, count);
  if (options.camera == SyntheticCameraKind::kStaticCamera) part = AddTurn(part, options.turn_rate_deg_per_s);
  clip.motion = part;
  const FeatureSet f = ExtractFeatures(part);
  clip.y_all_truth = f.y_all;
  const ExtremityJoints joints = FindExtremityJoints(part.skeleton);
  const Vec2 centre = ImageCentrePx(options.image_width, options.image_height);

  // The six points of every frame in the world, once.
  std::vector<Eigen::Matrix<double, 3, kNumTrackedPoints>> points(static_cast<size_t>(count));
  {
    SkeletonPose pose;
    for (int n = 0; n < count; ++n) {
      part.skeleton.ForwardKinematics(part.frames.row(n).transpose(), &pose);
      points[static_cast<size_t>(n)] = ExtremityPositions(pose, joints);
    }
  }
  // What a static camera observes: a point in its image, at least 5 cm in front.
  const auto sees = [](const PinholeCamera& camera, const Vec3& point, Vec2* px) {
    return camera.ProjectIfInFront(point, 0.05, px) && camera.InImage(*px);
  };

  if (options.camera == SyntheticCameraKind::kStaticCamera) {
    const int anchor = options.static_anchor == StaticAnchor::kPathMiddle ? count / 2 : 0;
    const Vec3 pelvis0 = f.root[anchor].position_m;
    const Vec3 dir = RotY(f.root[anchor].heading_deg) * ViewDirection(options.view);
    const auto place = [&](double distance) {
      return PinholeCamera::LookAt(pelvis0 + distance * dir, pelvis0, Vec3::UnitY(), options.focal_px,
                                   options.image_width, options.image_height);
    };
    clip.camera = place(options.distance_m);
    if (options.frame_whole_path) {
      const auto frames_everything = [&](const PinholeCamera& camera) {
        Vec2 px;
        for (const auto& p : points)
          for (int j = 0; j < kNumTrackedPoints; ++j)
            if (!sees(camera, p.col(j), &px)) return false;
        return true;
      };
      // 60 steps of 5 % reach 18.7 times distance_m; a path that does not fit
      // then keeps its unseen frames.
      double distance = options.distance_m;
      for (int k = 0; k < 60 && !frames_everything(clip.camera); ++k) clip.camera = place(distance *= 1.05);
    }
  }

  ObservationSequence& seq = clip.observations;
  seq.fps = part.fps;
  seq.image_width = options.image_width;
  seq.image_height = options.image_height;
  for (int n = 0; n < count; ++n) {
    const Eigen::Matrix<double, 3, kNumTrackedPoints>& p = points[static_cast<size_t>(n)];
    FrameObservation obs;
    obs.frame_index = static_cast<uint64_t>(n);
    obs.time_ns = static_cast<int64_t>(std::llround(n * 1e9 / part.fps));
    std::array<bool, kNumTrackedPoints> seen;
    seen.fill(true);
    const Mat3 heading_from_world = RotY(-f.root[n].heading_deg);
    if (options.camera == SyntheticCameraKind::kFixedView) {
      for (int j = 0; j < kNumTrackedPoints; ++j) {
        const Vec3 rel = heading_from_world * (p.col(j) - p.col(kPelvisIndex));
        obs.points_px[j] = centre + ProjectWeakPerspective(options.view, options.scale_px_per_m, rel, Vec3::Zero());
      }
      clip.true_views.push_back(options.view);
      clip.true_scale_px_per_m.push_back(options.scale_px_per_m);
    } else {
      for (int j = 0; j < kNumTrackedPoints; ++j) seen[j] = sees(clip.camera, p.col(j), &obs.points_px[j]);
      // The relative view: the camera seen from the pelvis in the heading frame.
      clip.true_views.push_back(ViewFromDirection(heading_from_world * (clip.camera.position_m - p.col(kPelvisIndex))));
      clip.true_scale_px_per_m.push_back(options.focal_px / clip.camera.ToCamera(p.col(kPelvisIndex)).z());
    }
    // Every point draws its noise and drop alike, seen or not, so that one
    // point leaving the image does not change the others' noise.
    CounterRng rng(options.seed, static_cast<uint64_t>(n), 0, RandomStream::kExperiment);
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      obs.visible[j] = true;
      obs.confidence[j] = 1.0;
      if (options.noise_px > 0) obs.points_px[j] += options.noise_px * Vec2(rng.Normal(), rng.Normal());
      const bool droppable = j < kNumExtremities || options.drop_pelvis;
      if ((droppable && rng.Uniform() < options.drop_fraction) || !seen[j]) {
        obs.visible[j] = false;
        obs.confidence[j] = 0.0;
      }
      if (!seen[j]) obs.points_px[j] = Vec2::Zero();
    }
    seq.frames.push_back(obs);
  }
  return clip;
}

}  // namespace hgpt
