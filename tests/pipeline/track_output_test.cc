// The BVH root of `track` (pipeline/track_output.h, TrackBvhMotion;
// docs/formats.md: Track output BVH): on E4's scene (a static camera 4 m away at view (60, 10), the
// walker turning 20 degrees/s; docs/design.md 5) the written BVH, read back,
// turns and travels with the true walker, seen from the camera. The files
// come from the product's path: points -> the pipeline -> TrackFileSink.
#include "pipeline/track_output.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/eval/synthetic.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "core/mocap/extremities.h"
#include "pipeline/sinks.h"
#include "pipeline/video_pipeline.h"
#include "tests/test_data.h"
#include "vision/points_detector.h"

namespace hgpt::pipeline {
namespace {

namespace fs = std::filesystem;

Mat3 RotY(double deg) { return Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitY()).toRotationMatrix(); }

std::string Asset(const std::string& name) { return std::string(HGPT_SOURCE_DIR) + "/assets/mocap/cmu/" + name; }

// Ground-plane facing of a pose from its hips (the same rule for the truth
// and the BVH, whatever their root's rest frame): yaw about +Y, degrees, of
// up x (left hip - right hip).
struct Ground {
  Vec3 pelvis_m;
  double heading_deg;
};
Ground GroundOf(const Skeleton& skeleton, const VecX& frame) {
  SkeletonPose pose;
  skeleton.ForwardKinematics(frame, &pose);
  const int l = skeleton.FindJoint("lfemur"), r = skeleton.FindJoint("rfemur");
  const Vec3 across = pose.position_m[l] - pose.position_m[r];
  const Vec3 facing = Vec3::UnitY().cross(across);
  return {pose.position_m[0], std::atan2(facing.x(), facing.z()) * 180.0 / M_PI};
}

struct RootErrors {
  double heading_mean_deg = 0.0;
  double heading_max_deg = 0.0;
  double path_mean_m = 0.0;
  double path_final_m = 0.0;
  double truth_turn_deg = 0.0;  // how far the walker turned
  double truth_travel_m = 0.0;  // and travelled
  double theta_error_deg = 0.0; // the tracker's mean azimuth error: the heading's floor
};

RootErrors Track(const HierarchicalModelSet& models, const SyntheticClip& clip, double focal_px, double gain,
                 bool image_size, const fs::path& dir) {
  // Appended, not "literal" + string: GCC 12 warns falsely (-Wrestrict, PR 105329) on that form.
  std::string name = "g";
  name.append(std::to_string(gain)).append("_f").append(std::to_string(focal_px)).append(image_size ? "_i" : "");
  const std::string prefix = (dir / name).string();
  VideoTrackOptions vo;
  vo.tracker.num_particles = 300;
  vo.tracker.seed = 3;
  vo.tracker.initial_view = {60.0, 10.0};
  vo.tracker.focal_px = 800.0;  // the tracker knows the camera; only the BVH's use of it varies
  vo.tracker.max_threads = 2;
  TrackFileOptions fo;
  fo.focal_px = focal_px;
  fo.image_translation_gain = gain;
  if (image_size) {
    fo.image_width = clip.observations.image_width;
    fo.image_height = clip.observations.image_height;
  }
  TrackFileSink sink(TrackFilePaths::WithPrefix(prefix), models, clip.observations.fps, "hierarchical", fo);
  vision::PointsFrameSource source(clip.observations, "e4");
  vision::PointsDetector detector(clip.observations);
  VideoTrackResult r;
  RunVideoTrackingInto(source, &detector, models, vo, {&sink}, &r);

  double theta_err = 0.0;
  for (size_t i = 0; i < r.frames.size(); ++i)
    theta_err += std::abs(WrapDeg180(r.frames[i].estimate.view.theta_deg - clip.true_views[i].theta_deg));

  const Motion bvh = ReadBvh(prefix + ".bvh");
  EXPECT_EQ(bvh.frames.rows(), clip.motion.NumFrames());
  // The truth seen from the camera: the BVH's world has the camera's optical
  // axis along -Z, so truth yaws turn by 180 - (the axis's yaw), and positions
  // are taken relative to the camera's ground point.
  const Vec3 forward = clip.camera.camera_from_world.row(2).transpose();
  const double axis_yaw = std::atan2(forward.x(), forward.z()) * 180.0 / M_PI;
  const Mat3 to_bvh = RotY(180.0 - axis_yaw);
  // The BVH's camera is where the written pelvis started plus focal / S
  // along +Z; compare relative to the start instead, both paths turned into
  // the camera's frame.
  const Ground t0 = GroundOf(clip.motion.skeleton, clip.motion.frames.row(0).transpose());
  const Ground b0 = GroundOf(bvh.skeleton, bvh.frames.row(0).transpose());
  RootErrors e;
  e.theta_error_deg = theta_err / static_cast<double>(r.frames.size());
  const int n = static_cast<int>(bvh.frames.rows());
  int counted = 0;
  for (int f = 0; f < n; ++f) {
    const Ground t = GroundOf(clip.motion.skeleton, clip.motion.frames.row(f).transpose());
    const Ground b = GroundOf(bvh.skeleton, bvh.frames.row(f).transpose());
    const double dh = std::abs(WrapDeg180(b.heading_deg - (t.heading_deg + 180.0 - axis_yaw)));
    Vec3 dt = to_bvh * (t.pelvis_m - t0.pelvis_m);
    Vec3 db = b.pelvis_m - b0.pelvis_m;
    dt.y() = db.y() = 0.0;
    const double dp = (db - dt).norm();
    e.heading_max_deg = std::max(e.heading_max_deg, dh);
    e.heading_mean_deg += dh;
    e.path_mean_m += dp;
    ++counted;
    if (f == n - 1) {
      e.path_final_m = dp;
      e.truth_turn_deg = std::abs(WrapDeg180(t.heading_deg - t0.heading_deg));
      e.truth_travel_m = dt.norm();
    }
  }
  e.heading_mean_deg /= counted;
  e.path_mean_m /= counted;
  return e;
}

TEST(TrackBvhRoot, FollowsATurningWalkerSeenByAStaticCamera) {
  const Skeleton skeleton = ReadAsf(Asset("35.asf"));
  const Motion walk = Subsample(ReadAmc(Asset("35_01.amc"), skeleton), 30.0);
  ModelSetOptions mo;
  mo.grid.theta_step_deg = 30.0;
  mo.grid.phi_step_deg = 30.0;
  mo.grid.phi_min_deg = 0.0;
  mo.grid.phi_max_deg = 30.0;
  mo.full_gpdm.minimize.max_iterations = 80;
  mo.view_gpdm.minimize.max_iterations = 40;
  mo.lift.num_restarts = 1;
  mo.lift.minimize.max_iterations = 40;
  const HierarchicalModelSet models = TrainModelSet({{"35_01", walk}}, mo);

  SyntheticOptions so;
  so.camera = SyntheticCameraKind::kStaticCamera;
  so.view = {60.0, 10.0};
  so.distance_m = 4.0;
  so.focal_px = 800.0;
  so.turn_rate_deg_per_s = 20.0;
  // The camera backs away until it sees the whole walk (from 4 m the walker
  // leaves the image after 40 frames).
  so.frame_whole_path = true;
  const SyntheticClip clip = MakeSyntheticClip(walk, 0, 75, so);  // 2.5 s: 50 degrees of turn

  const fs::path dir = testing::TempDir("e4");
  const double gain = TrackFileOptions{}.image_translation_gain;
  const RootErrors with = Track(models, clip, 800.0, gain, true, dir);
  const RootErrors no_size = Track(models, clip, 800.0, gain, false, dir);
  const RootErrors bearing_only = Track(models, clip, 800.0, 0.0, true, dir);
  const RootErrors theta_only = Track(models, clip, 0.0, 0.0, false, dir);
  const auto print = [](const char* name, const RootErrors& e) {
    std::printf("BVH root, %-26s heading mean %5.1f max %5.1f deg; path mean %.3f final %.3f m "
                "(truth: turned %.0f deg, travelled %.2f m; tracker theta error %.1f deg)\n",
                name, e.heading_mean_deg, e.heading_max_deg, e.path_mean_m, e.path_final_m, e.truth_turn_deg,
                e.truth_travel_m, e.theta_error_deg);
  };
  print("bearing + image (default)", with);
  print("bearing + du, no image size", no_size);
  print("bearing, steps only", bearing_only);
  print("-theta, steps only", theta_only);
  ASSERT_GT(with.truth_turn_deg, 40.0);  // the scene really turns
  ASSERT_GT(with.truth_travel_m, 2.0);   // and travels
  // Bounds, measured (docs/formats.md: Track output BVH, "BVH root"). The heading
  // is the camera's bearing minus the tracked azimuth: as good as the
  // tracker's view (5.1 degrees here, along the ray), and far better than
  // -theta alone (12.6), which ignores that the walker crosses the camera's
  // field.
  EXPECT_LT(with.heading_mean_deg, with.theta_error_deg + 2.0);
  EXPECT_LT(with.heading_mean_deg, 20.0);
  EXPECT_LT(with.heading_mean_deg, theta_only.heading_mean_deg - 5.0);
  // The path: the learned steps pulled toward the image's measurement
  // (measured 0.27 m mean, 0.05 m after 3.1 m; 0.14 and 0.25 from the steps
  // alone: the image keeps the end of the path, not its mean).
  EXPECT_LT(with.path_mean_m, 0.3);
  EXPECT_LT(with.path_final_m, 0.25);
  EXPECT_LT(with.path_final_m, bearing_only.path_final_m);
  EXPECT_LT(no_size.path_mean_m, 0.6);
}

}  // namespace
}  // namespace hgpt::pipeline
