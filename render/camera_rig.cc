#include "render/camera_rig.h"
#include "core/common/check_option.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/error.h"

namespace hgpt {
namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

Mat3 WorldFromHeading(double heading_deg) {
  return Eigen::AngleAxisd(heading_deg * kDegToRad, Vec3::UnitY()).toRotationMatrix();
}

ViewAngles RelativeView(const Vec3& camera_position_m, const BodyPlacement& body) {
  return ViewFromDirection(WorldFromHeading(body.heading_deg).transpose() * (camera_position_m - body.pelvis_m));
}

bool CameraRigOptions::Check(std::string* error) const {
  const OptionFailure fail(error, "CameraRigOptions: ");
  if (!std::isfinite(view.theta_deg))
    return fail("view.theta_deg must be finite (got " + std::to_string(view.theta_deg) + ")");
  if (!(view.phi_deg >= -90.0 && view.phi_deg <= 90.0))
    return fail("view.phi_deg must be in [-90, 90] (got " + std::to_string(view.phi_deg) + ")");
  if (!(distance_m > 0.0) || !std::isfinite(distance_m))
    return fail("distance_m must be > 0 (got " + std::to_string(distance_m) + ")");
  if (!(vertical_fov_deg > 0.0 && vertical_fov_deg < 180.0))
    return fail("vertical_fov_deg must be in (0, 180) (got " + std::to_string(vertical_fov_deg) + ")");
  if (width <= 0) return fail("width must be > 0 (got " + std::to_string(width) + ")");
  if (height <= 0) return fail("height must be > 0 (got " + std::to_string(height) + ")");
  if (!(near_m > 0.0 && near_m < distance_m))
    return fail("near_m must be in (0, distance_m) (got " + std::to_string(near_m) + ")");
  if (!(far_m > distance_m))
    return fail("far_m must be > distance_m (got " + std::to_string(far_m) + ")");
  return true;
}

CameraRig::CameraRig(const CameraRigOptions& options, const BodyPlacement& anchor)
    : options_(options), anchor_(anchor) {
  ThrowIfInvalid(options_);
  if (!anchor_.pelvis_m.allFinite() || !std::isfinite(anchor_.heading_deg))
    throw OptionsError("CameraRig: the anchor placement must be finite");
}

Camera CameraRig::CameraAround(const BodyPlacement& around) const {
  const Mat3 world_from_heading = WorldFromHeading(around.heading_deg);
  const Mat23 rows = ProjectionRows(options_.view);  // right, down in the heading frame
  Camera camera;
  camera.target_m = around.pelvis_m;
  camera.position_m = around.pelvis_m + options_.distance_m * (world_from_heading * ViewDirection(options_.view));
  camera.up = -(world_from_heading * rows.row(1).transpose());
  camera.width = options_.width;
  camera.height = options_.height;
  camera.focal_px = 0.5 * options_.height / std::tan(0.5 * options_.vertical_fov_deg * kDegToRad);
  camera.near_m = options_.near_m;
  camera.far_m = options_.far_m;
  return camera;
}

Camera CameraRig::CameraFor(const BodyPlacement& current) const {
  return CameraAround(options_.mode == CameraRigMode::kStatic ? anchor_ : current);
}

ViewAngles CameraRig::TrueView(const BodyPlacement& current) const {
  return RelativeView(CameraFor(current).position_m, current);
}

CameraRigMode ParseCameraRigMode(const std::string& text) {
  if (text == "static") return CameraRigMode::kStatic;
  if (text == "follow") return CameraRigMode::kFollow;
  throw OptionsError("camera mode must be 'static' or 'follow' (got '" + text + "')");
}

}  // namespace hgpt
