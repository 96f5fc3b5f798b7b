#pragma once
// The camera the renderer draws with: a look-at pinhole camera (position,
// target, up) plus what GL needs (clipping planes, GL matrices).
//
// The camera model itself (conventions, principal point, projection) is
// core/geometry/pinhole.h: ToPinhole() converts exactly, and Project, Depth
// and the other queries below are that camera's. World: metres, +Y up;
// camera frame x right, y down, z forward; integer pixel (u, v) is the
// CENTRE of column u, row v. ProjectionMatrixGl() maps points to exactly the
// same place in a GL framebuffer once the read-back is flipped so its first
// row is the top (see BodyRenderer).

#include <optional>
#include <string>

#include "core/common/eigen_types.h"
#include "core/geometry/pinhole.h"

namespace hgpt {

struct Camera {
  Vec3 position_m = Vec3(0.0, 1.0, 5.0);  // optical centre, world
  Vec3 target_m = Vec3(0.0, 1.0, 0.0);    // a world point on the optical axis
  Vec3 up = Vec3(0.0, 1.0, 0.0);          // world direction that shows as up (-v); not parallel to the axis
  double focal_px = 600.0;                // focal length, pixels (square pixels); > 0
  int width = 640;                        // image width, pixels; > 0
  int height = 480;                       // image height, pixels; > 0
  std::optional<Vec2> principal_point_px; // unset: the image centre, ImageCentrePx(width, height)
  double near_m = 0.05;                   // GL near clipping distance, metres; > 0
  double far_m = 500.0;                   // GL far clipping distance, metres; > near_m

  // Validates every field; the message names the field and the value.
  bool Check(std::string* error) const;

  // The same camera as a core pinhole camera: LookAtRotation of position_m,
  // target_m and up, and the intrinsics and principal point as given.
  PinholeCamera ToPinhole() const;

  // The queries below are ToPinhole()'s (core/geometry/pinhole.h), kept here
  // for the renderer's many callers.
  // The principal point in pixels (the explicit one or the image centre).
  Vec2 PrincipalPoint() const;
  // Rotation whose rows are the camera's right, down and forward axes in
  // world coordinates: p_camera = R * (p_world - position_m).
  Mat3 CameraFromWorldRotation() const;
  // Distance of a world point along the optical axis (camera z), metres.
  double Depth(const Vec3& point_in_world) const;
  // Pinhole projection to pixels (PinholeCamera::Project).
  Vec2 Project(const Vec3& point_in_world) const;
  // Projects when the camera z is >= near_m; returns false (and leaves *px)
  // otherwise.
  bool ProjectIfInFront(const Vec3& point_in_world, Vec2* px) const;
  // True when a pixel position lies on the image: -0.5 <= u < width - 0.5, same for v.
  bool InImage(const Vec2& px) const;
  // The intrinsic matrix K (3x3) of Project.
  Mat3 Intrinsics() const;

  // GL view matrix: GL eye coordinates (x right, y up, looking down -z) from world.
  Eigen::Matrix4d ViewMatrixGl() const;
  // GL projection matrix to clip space such that, with viewport (0, 0, width,
  // height) and the read-back flipped vertically, a world point lands on
  // pixel Project(point) exactly; depth maps near_m..far_m to -1..1.
  Eigen::Matrix4d ProjectionMatrixGl() const;
};

// A camera looking from position_m at target_m with world +Y up and a
// vertical field of view in degrees (focal = height / 2 / tan(fov / 2)).
Camera MakeLookAtCamera(const Vec3& position_m, const Vec3& target_m, int width, int height,
                        double vertical_fov_deg);

}  // namespace hgpt
