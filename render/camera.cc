#include "render/camera.h"

#include <cmath>
#include <string>

namespace hgpt {

bool Camera::Check(std::string* error) const {
  std::string message;
  bool ok = CheckLookAt(position_m, target_m, up, &message) && ToPinhole().Check(&message);
  if (ok && !(near_m > 0.0)) {
    message = "near_m must be > 0 (got " + std::to_string(near_m) + ")";
    ok = false;
  }
  if (ok && !(far_m > near_m)) {
    message = "far_m must be > near_m (got far_m " + std::to_string(far_m) + ", near_m " + std::to_string(near_m) + ")";
    ok = false;
  }
  if (!ok && error) *error = "Camera: " + message;
  return ok;
}

PinholeCamera Camera::ToPinhole() const {
  PinholeCamera pinhole;
  pinhole.camera_from_world = LookAtRotation(position_m, target_m, up);
  pinhole.position_m = position_m;
  pinhole.focal_px = focal_px;
  pinhole.width = width;
  pinhole.height = height;
  pinhole.principal_point_px = principal_point_px;
  return pinhole;
}

Vec2 Camera::PrincipalPoint() const { return ToPinhole().PrincipalPoint(); }

Mat3 Camera::CameraFromWorldRotation() const { return LookAtRotation(position_m, target_m, up); }

double Camera::Depth(const Vec3& point_in_world) const { return ToPinhole().Depth(point_in_world); }

Vec2 Camera::Project(const Vec3& point_in_world) const { return ToPinhole().Project(point_in_world); }

bool Camera::ProjectIfInFront(const Vec3& point_in_world, Vec2* px) const {
  return ToPinhole().ProjectIfInFront(point_in_world, near_m, px);
}

bool Camera::InImage(const Vec2& px) const { return ToPinhole().InImage(px); }

Mat3 Camera::Intrinsics() const { return ToPinhole().Intrinsics(); }

Eigen::Matrix4d Camera::ViewMatrixGl() const {
  // GL eye = diag(1, -1, -1) * camera frame.
  Mat3 r = CameraFromWorldRotation();
  r.row(1) *= -1.0;
  r.row(2) *= -1.0;
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.topLeftCorner<3, 3>() = r;
  view.topRightCorner<3, 1>() = -r * position_m;
  return view;
}

Eigen::Matrix4d Camera::ProjectionMatrixGl() const {
  // Window x of pixel centre u is u + 0.5; window y (bottom-up) of row v is
  // height - (v + 0.5). Solving x_ndc = 2 x_win / W - 1 with u = f x/z + cx
  // (camera z = -eye z) gives the terms below.
  const Vec2 c = PrincipalPoint();
  const double w = width;
  const double h = height;
  const double n = near_m;
  const double f = far_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * focal_px / w;
  p(0, 2) = 1.0 - 2.0 * (c.x() + 0.5) / w;
  p(1, 1) = 2.0 * focal_px / h;
  p(1, 2) = 2.0 * (c.y() + 0.5) / h - 1.0;
  p(2, 2) = -(f + n) / (f - n);
  p(2, 3) = -2.0 * f * n / (f - n);
  p(3, 2) = -1.0;
  return p;
}

Camera MakeLookAtCamera(const Vec3& position_m, const Vec3& target_m, int width, int height,
                        double vertical_fov_deg) {
  Camera camera;
  camera.position_m = position_m;
  camera.target_m = target_m;
  camera.width = width;
  camera.height = height;
  camera.focal_px = 0.5 * height / std::tan(0.5 * vertical_fov_deg * M_PI / 180.0);
  return camera;
}

}  // namespace hgpt
