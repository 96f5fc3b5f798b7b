#include "core/geometry/pinhole.h"

#include "core/common/check_option.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hgpt {
namespace {

std::string VecText(const Vec3& v) {
  // snprintf rather than "(" + std::to_string(...): GCC 12 warns falsely
  // (-Wrestrict, PR 105329) on operator+ with a literal on the left.
  char text[96];
  std::snprintf(text, sizeof(text), "(%g, %g, %g)", v.x(), v.y(), v.z());
  return text;
}

// u = f x / z + cx, v = f y / z + cy of a point in the camera frame.
Vec2 PixelOf(const PinholeCamera& camera, const Vec3& p) {
  const Vec2 c = camera.PrincipalPoint();
  return Vec2(camera.focal_px * p.x() / p.z() + c.x(), camera.focal_px * p.y() / p.z() + c.y());
}

}  // namespace

Vec2 ImageCentrePx(int width, int height) { return Vec2(0.5 * (width - 1), 0.5 * (height - 1)); }

Mat3 LookAtRotation(const Vec3& position_m, const Vec3& target_m, const Vec3& up) {
  const Vec3 forward = (target_m - position_m).normalized();
  const Vec3 right = forward.cross(up).normalized();
  const Vec3 down = forward.cross(right);
  Mat3 r;
  r.row(0) = right.transpose();
  r.row(1) = down.transpose();
  r.row(2) = forward.transpose();
  return r;
}

bool CheckLookAt(const Vec3& position_m, const Vec3& target_m, const Vec3& up, std::string* error) {
  if (!position_m.allFinite()) return FailCheck(error, "position_m must be finite (got " + VecText(position_m) + ")");
  if (!target_m.allFinite()) return FailCheck(error, "target_m must be finite (got " + VecText(target_m) + ")");
  const Vec3 axis = target_m - position_m;
  if (!(axis.norm() > 1e-9))
    return FailCheck(error, "position_m and target_m must differ (both " + VecText(position_m) + ")");
  if (!(up.norm() > 1e-12) || !up.allFinite())
    return FailCheck(error, "up must be a non-zero finite vector (got " + VecText(up) + ")");
  // sin of the angle between up and the axis; below ~0.06 degrees the image
  // roll is numerically undefined.
  if (!(axis.normalized().cross(up.normalized()).norm() > 1e-3))
    return FailCheck(error, "up " + VecText(up) + " is parallel to the viewing direction " + VecText(axis.normalized()));
  return true;
}

PinholeCamera PinholeCamera::LookAt(const Vec3& position_m, const Vec3& target_m, const Vec3& up,
                                    double focal_px, int width, int height,
                                    const std::optional<Vec2>& principal_point_px) {
  std::string error;
  if (!CheckLookAt(position_m, target_m, up, &error)) {
    throw std::invalid_argument("PinholeCamera::LookAt: " + error);
  }
  PinholeCamera camera;
  camera.camera_from_world = LookAtRotation(position_m, target_m, up);
  camera.position_m = position_m;
  camera.focal_px = focal_px;
  camera.width = width;
  camera.height = height;
  camera.principal_point_px = principal_point_px;
  return camera;
}

bool PinholeCamera::Check(std::string* error) const {
  if (!(focal_px > 0.0) || !std::isfinite(focal_px))
    return FailCheck(error, "focal_px must be > 0 (got " + std::to_string(focal_px) + ")");
  if (width <= 0) return FailCheck(error, "width must be > 0 (got " + std::to_string(width) + ")");
  if (height <= 0) return FailCheck(error, "height must be > 0 (got " + std::to_string(height) + ")");
  if (principal_point_px && !principal_point_px->allFinite()) return FailCheck(error, "principal_point_px must be finite");
  if (!position_m.allFinite()) return FailCheck(error, "position_m must be finite (got " + VecText(position_m) + ")");
  if (!camera_from_world.allFinite() ||
      !((camera_from_world * camera_from_world.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-9) ||
      !(camera_from_world.determinant() > 0.0))
    return FailCheck(error, "camera_from_world must be a rotation");
  return true;
}

Vec2 PinholeCamera::PrincipalPoint() const {
  return principal_point_px ? *principal_point_px : ImageCentrePx(width, height);
}

Mat3 PinholeCamera::Intrinsics() const {
  const Vec2 c = PrincipalPoint();
  Mat3 k;
  k << focal_px, 0.0, c.x(), 0.0, focal_px, c.y(), 0.0, 0.0, 1.0;
  return k;
}

Vec3 PinholeCamera::ToCamera(const Vec3& point_in_world) const {
  return camera_from_world * (point_in_world - position_m);
}

double PinholeCamera::Depth(const Vec3& point_in_world) const {
  // A contiguous copy of the axis: the dot then sums in the same order as
  // forward.dot() everywhere else (a strided row would sum differently).
  const Vec3 forward = camera_from_world.row(2).transpose();
  return forward.dot(point_in_world - position_m);
}

Vec2 PinholeCamera::Project(const Vec3& point_in_world) const { return PixelOf(*this, ToCamera(point_in_world)); }

bool PinholeCamera::ProjectIfInFront(const Vec3& point_in_world, double min_depth_m, Vec2* px) const {
  const Vec3 p = ToCamera(point_in_world);
  if (!(p.z() >= min_depth_m)) return false;
  *px = PixelOf(*this, p);
  return true;
}

bool PinholeCamera::InImage(const Vec2& px) const {
  return px.x() >= -0.5 && px.x() < width - 0.5 && px.y() >= -0.5 && px.y() < height - 0.5;
}

Vec3 PinholeCamera::RayDirection(const Vec2& px) const {
  const Vec2 c = PrincipalPoint();
  const Vec3 in_camera((px.x() - c.x()) / focal_px, (px.y() - c.y()) / focal_px, 1.0);
  return (camera_from_world.transpose() * in_camera).normalized();
}

Vec3 LevelCameraUp(const Vec3& ray, double phi_deg) {
  const Vec3 r = ray.normalized();
  // up . (-r) = cos p r_y + sin p r_z = sin phi. With (r_y, r_z) = h (cos d,
  // sin d) and c = sin phi / h = cos g, the pitch is p = d - g (g in
  // [0, pi]), written out without the angles (the tracker calls this for
  // every particle and frame).
  const double a = r.y(), b = r.z();
  const double h = std::hypot(a, b);
  const double c = std::clamp(std::sin(phi_deg * M_PI / 180.0) / h, -1.0, 1.0);
  const double sg = std::sqrt(1.0 - c * c);
  const double cos_p = (a * c + b * sg) / h, sin_p = (b * c - a * sg) / h;
  return Vec3(0.0, -cos_p, -sin_p);
}

RayCamera::RayCamera(double focal_px, const Vec2& principal_point_px, const Vec2& anchor_px, double phi_deg)
    : focal_px_(focal_px), principal_point_px_(principal_point_px) {
  if (!(focal_px > 0.0) || !std::isfinite(focal_px))
    throw std::invalid_argument("RayCamera: focal_px must be > 0 (got " + std::to_string(focal_px) + ")");
  if (!principal_point_px.allFinite() || !anchor_px.allFinite() || !std::isfinite(phi_deg))
    throw std::invalid_argument("RayCamera: the principal point, the anchor and phi must be finite");
  const Vec3 ray((anchor_px.x() - principal_point_px.x()) / focal_px,
                 (anchor_px.y() - principal_point_px.y()) / focal_px, 1.0);
  ray_length_ = ray.norm();
  const Vec3 forward = ray / ray_length_;
  const Vec3 up = LevelCameraUp(forward, phi_deg);
  // The same axes as LookAtRotation with the world's up.
  const Vec3 right = forward.cross(up).normalized();
  const Vec3 down = forward.cross(right);
  virtual_from_camera_.row(0) = right.transpose();
  virtual_from_camera_.row(1) = down.transpose();
  virtual_from_camera_.row(2) = forward.transpose();
}

bool RayCamera::Map(const Mat3& rotation, const Vec2& px, Vec2* out) const {
  const Vec3 d = rotation * Vec3((px.x() - principal_point_px_.x()) / focal_px_,
                                 (px.y() - principal_point_px_.y()) / focal_px_, 1.0);
  if (!(d.z() > 1e-9)) return false;
  *out = principal_point_px_ + focal_px_ * d.head<2>() / d.z();
  return true;
}

bool RayCamera::ToVirtual(const Vec2& px, Vec2* out) const { return Map(virtual_from_camera_, px, out); }

bool RayCamera::FromVirtual(const Vec2& px, Vec2* out) const { return Map(virtual_from_camera_.transpose(), px, out); }

}  // namespace hgpt
