#pragma once
// The pinhole camera of HGPTrack: intrinsics, extrinsics and the projection,
// without GL (render/camera.h adds the GL matrices and clipping planes on top
// of this model and converts to it exactly).
//
// Conventions. World: metres, +Y up (view_sphere.h). Camera frame (OpenCV):
// x right, y down, z forward along the optical axis. Pixels (OpenCV): u to
// the right, v down, and integer (u, v) is the CENTRE of pixel column u, row
// v, so a width x height image covers [-0.5, width - 0.5] x
// [-0.5, height - 0.5] and its centre is ((width - 1) / 2, (height - 1) / 2),
// the default principal point.

#include <optional>
#include <string>

#include "core/common/eigen_types.h"

namespace hgpt {

// The centre of a width x height image in pixel coordinates (pixel centres
// at integers): ((width - 1) / 2, (height - 1) / 2). The principal point when
// none is given.
Vec2 ImageCentrePx(int width, int height);

// The one look-at rule: the camera at position_m looks at target_m, and the
// world direction `up` shows as up in the image (-v). Rows of the result are
// the camera's right, down and forward axes in world coordinates:
// forward = normalize(target - position), right = normalize(forward x up),
// down = forward x right. Meaningful only when CheckLookAt passes.
Mat3 LookAtRotation(const Vec3& position_m, const Vec3& target_m, const Vec3& up);
// Validates a look-at: finite points that differ, a non-zero finite `up` not
// within ~0.06 degrees of the viewing direction. The message names the
// argument and the value, with no prefix.
bool CheckLookAt(const Vec3& position_m, const Vec3& target_m, const Vec3& up, std::string* error);

struct PinholeCamera {
  Mat3 camera_from_world = Mat3::Identity();  // rows: right, down, forward (world); p_camera = R (p - position_m)
  Vec3 position_m = Vec3::Zero();             // optical centre, world
  double focal_px = 600.0;                    // focal length, pixels (square pixels); > 0
  int width = 640;                            // image width, pixels; > 0
  int height = 480;                           // image height, pixels; > 0
  std::optional<Vec2> principal_point_px;     // unset: ImageCentrePx(width, height)

  // A camera at position_m looking at target_m with world `up` shown as up
  // (LookAtRotation), with the given intrinsics. Throws
  // std::invalid_argument with CheckLookAt's message when the look-at is
  // degenerate.
  static PinholeCamera LookAt(const Vec3& position_m, const Vec3& target_m, const Vec3& up,
                              double focal_px, int width, int height,
                              const std::optional<Vec2>& principal_point_px = std::nullopt);

  // Validates the intrinsics and the pose (finite position, a rotation);
  // the message names the field and the value, with no type prefix (so
  // render's Camera::Check can use it as its own).
  bool Check(std::string* error) const;

  // The principal point in pixels (the explicit one or the image centre).
  Vec2 PrincipalPoint() const;
  // The intrinsic matrix K (3x3) of Project.
  Mat3 Intrinsics() const;
  // A world point in the camera frame (x right, y down, z forward), metres.
  Vec3 ToCamera(const Vec3& point_in_world) const;
  // Distance of a world point along the optical axis (camera z), metres.
  double Depth(const Vec3& point_in_world) const;
  // Pinhole projection to pixels, u = f x / z + cx, v = f y / z + cy. Only
  // meaningful for points in front (Depth() > 0; others are mirrored through
  // the centre); ProjectIfInFront tests and projects at once.
  Vec2 Project(const Vec3& point_in_world) const;
  // Projects when the camera z is >= min_depth_m; returns false (and leaves
  // *px) otherwise.
  bool ProjectIfInFront(const Vec3& point_in_world, double min_depth_m, Vec2* px) const;
  // True when a pixel position lies on the image: -0.5 <= u < width - 0.5,
  // same for v.
  bool InImage(const Vec2& px) const;
  // Unit vector from the optical centre through a pixel, world frame.
  Vec3 RayDirection(const Vec2& px) const;
};

// docs/design.md: The camera along the ray. The world's up in the frame of a
// level camera (no roll: its x axis horizontal) pitched down so that a point
// on `ray` (camera frame, any length, z > 0) sees the camera at elevation
// phi_deg: up . (-ray / |ray|) = sin phi. A level camera pitched down by p
// has up (0, -cos p, -sin p). When no pitch reaches phi (phi near +-90
// with the ray far off the axis) the nearest one is taken.
Vec3 LevelCameraUp(const Vec3& ray, double phi_deg);

// docs/design.md: The camera along the ray. A virtual camera at the real
// one's centre, with its focal length and principal point, turned to look
// along the ray through `anchor_px`, with the world's up (LevelCameraUp at
// phi_deg) shown as up. Weak perspective about its axis is what the view
// models of eq. 23 assume; a real camera sees a body off its axis sheared and
// rolled instead. ToVirtual maps a real pixel to the virtual camera's
// (the anchor goes to the principal point), FromVirtual back (the homography
// K R K^-1 and its inverse).
class RayCamera {
 public:
  // focal_px > 0 and finite pixels; throws std::invalid_argument otherwise.
  RayCamera(double focal_px, const Vec2& principal_point_px, const Vec2& anchor_px, double phi_deg);
  // The pixel of the virtual camera that shows the real pixel's ray. False
  // (and *out untouched) for a ray at 90 degrees or more from the anchor's.
  bool ToVirtual(const Vec2& px, Vec2* out) const;
  // The real pixel of a virtual one; false for a ray behind the real camera.
  bool FromVirtual(const Vec2& px, Vec2* out) const;
  // |((u - cx) / f, (v - cy) / f, 1)| of the anchor: the distance along its
  // ray per unit of depth.
  double ray_length() const { return ray_length_; }

 private:
  // The pixel of the ray rotation * K^-1 (px, 1); false behind the camera.
  bool Map(const Mat3& rotation, const Vec2& px, Vec2* out) const;

  double focal_px_;
  Vec2 principal_point_px_;
  double ray_length_;
  Mat3 virtual_from_camera_;  // rows: the virtual camera's right, down and forward axes in the real camera's frame
};

}  // namespace hgpt
