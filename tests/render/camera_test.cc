#include "render/camera.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "core/common/error.h"

namespace hgpt {
namespace {

Camera OffCentreCamera() {
  Camera c;
  c.position_m = Vec3(1.0, 1.6, 4.0);
  c.target_m = Vec3(0.0, 0.9, 0.0);
  c.focal_px = 520.0;
  c.width = 320;
  c.height = 200;
  c.principal_point_px = Vec2(170.25, 93.5);
  return c;
}

TEST(Camera, ProjectsTheTargetToThePrincipalPoint) {
  const Camera c = OffCentreCamera();
  const Vec2 px = c.Project(c.target_m);
  EXPECT_NEAR(px.x(), 170.25, 1e-9);
  EXPECT_NEAR(px.y(), 93.5, 1e-9);
  Camera centred = c;
  centred.principal_point_px.reset();
  EXPECT_TRUE(centred.PrincipalPoint().isApprox(Vec2(159.5, 99.5)));
}

TEST(Camera, ImageAxesAreRightAndDown) {
  // Camera on +Z looking at the origin: world +X is image right, +Y image up.
  Camera c;
  c.position_m = Vec3(0, 0, 5);
  c.target_m = Vec3::Zero();
  const Vec2 centre = c.Project(Vec3::Zero());
  EXPECT_GT(c.Project(Vec3(0.1, 0, 0)).x(), centre.x());
  EXPECT_LT(c.Project(Vec3(0, 0.1, 0)).y(), centre.y());
  EXPECT_NEAR(c.Depth(Vec3(0.3, -0.2, 1.0)), 4.0, 1e-12);
  EXPECT_TRUE(c.ToPinhole().ToCamera(Vec3(0, 0.1, 0)).isApprox(Vec3(0, -0.1, 5)));
}

TEST(Camera, RayDirectionInvertsProjection) {
  const Camera c = OffCentreCamera();
  const Vec3 p(0.4, 0.2, -0.7);
  const Vec3 ray = c.ToPinhole().RayDirection(c.Project(p));
  EXPECT_LT((ray - (p - c.position_m).normalized()).norm(), 1e-12);
}

// The GL matrices must put every point on the pixel Project gives: window
// coordinates (x_w, y_w) with y up, pixel centre u = x_w - 0.5 and, after the
// vertical flip, v = height - y_w - 0.5.
TEST(Camera, GlMatricesAgreeWithProject) {
  const Camera c = OffCentreCamera();
  const Eigen::Matrix4d pv = c.ProjectionMatrixGl() * c.ViewMatrixGl();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p = c.target_m + Vec3(u(rng), u(rng), u(rng));
    const Eigen::Vector4d clip = pv * p.homogeneous();
    const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
    const double x_w = 0.5 * (ndc.x() + 1.0) * c.width;
    const double y_w = 0.5 * (ndc.y() + 1.0) * c.height;
    const Vec2 px = c.Project(p);
    EXPECT_NEAR(x_w - 0.5, px.x(), 1e-9);
    EXPECT_NEAR(c.height - y_w - 0.5, px.y(), 1e-9);
    EXPECT_NEAR(clip.w(), c.Depth(p), 1e-9);
  }
  // Depth range: near -> -1, far -> +1.
  const Vec3 axis = (c.target_m - c.position_m).normalized();
  for (const auto& [dist, expected] : {std::pair{c.near_m, -1.0}, std::pair{c.far_m, 1.0}}) {
    const Eigen::Vector4d clip = pv * (c.position_m + dist * axis).homogeneous();
    EXPECT_NEAR(clip.z() / clip.w(), expected, 1e-9);
  }
}

TEST(Camera, IntrinsicsMatchProject) {
  const Camera c = OffCentreCamera();
  const Vec3 p(0.3, 1.2, -0.4);
  const Vec3 h = c.Intrinsics() * c.ToPinhole().ToCamera(p);
  EXPECT_LT((h.head<2>() / h.z() - c.Project(p)).norm(), 1e-9);
}

TEST(Camera, InImageAndProjectIfInFront) {
  Camera c;
  EXPECT_TRUE(c.InImage(Vec2(-0.5, -0.5)));
  EXPECT_FALSE(c.InImage(Vec2(639.5, 10)));
  EXPECT_FALSE(c.InImage(Vec2(10, -0.51)));
  Vec2 px(-1, -1);
  EXPECT_FALSE(c.ProjectIfInFront(c.position_m + Vec3(0, 0, 1), &px));  // behind
  EXPECT_EQ(px, Vec2(-1, -1));
  EXPECT_TRUE(c.ProjectIfInFront(c.target_m, &px));
}

// render's Camera is the core PinholeCamera plus GL: built independently
// with PinholeCamera::LookAt, the core camera gives bit-identical pixels,
// depths and visibility, and both default to the same principal point.
TEST(Camera, ProjectsExactlyAsTheCorePinholeCamera) {
  Camera tilted = OffCentreCamera();
  tilted.up = Vec3(0.3, 1.0, -0.1);
  Camera far_centred;
  far_centred.position_m = Vec3(60.0, 20.0, -70.0);
  far_centred.target_m = Vec3::Zero();
  far_centred.focal_px = 9000.0;
  far_centred.width = 1280;
  far_centred.height = 721;
  far_centred.near_m = 1.0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const Camera& c : {Camera(), OffCentreCamera(), tilted, far_centred}) {
    ASSERT_TRUE(c.Check(nullptr));
    const PinholeCamera core =
        PinholeCamera::LookAt(c.position_m, c.target_m, c.up, c.focal_px, c.width, c.height, c.principal_point_px);
    EXPECT_EQ(c.ToPinhole().camera_from_world, core.camera_from_world);
    EXPECT_EQ(c.CameraFromWorldRotation(), core.camera_from_world);
    EXPECT_EQ(c.PrincipalPoint(), core.PrincipalPoint());
    EXPECT_EQ(c.Intrinsics(), core.Intrinsics());
    for (int i = 0; i < 200; ++i) {
      const Vec3 p = c.target_m + Vec3(u(rng), u(rng), u(rng));
      EXPECT_EQ(c.Project(p), core.Project(p));
      EXPECT_EQ(c.Depth(p), core.Depth(p));
      // The depth the ground truth has always written: along the unit axis.
      EXPECT_EQ(c.Depth(p), (c.target_m - c.position_m).normalized().dot(p - c.position_m));
      Vec2 a(0, 0), b(0, 0);
      EXPECT_EQ(c.ProjectIfInFront(p, &a), core.ProjectIfInFront(p, c.near_m, &b));
      EXPECT_EQ(a, b);
      EXPECT_EQ(c.InImage(a), core.InImage(a));
    }
  }
  // One default principal point: the image centre, for any size.
  EXPECT_EQ(Camera().PrincipalPoint(), PinholeCamera().PrincipalPoint());
  EXPECT_EQ(Camera().PrincipalPoint(), Vec2(319.5, 239.5));
  EXPECT_EQ(far_centred.PrincipalPoint(), ImageCentrePx(1280, 721));
  EXPECT_EQ(far_centred.ToPinhole().PrincipalPoint(), Vec2(639.5, 360.0));
}

std::string CheckMessage(const Camera& c) {
  std::string error;
  EXPECT_FALSE(c.Check(&error));
  return error;
}

TEST(Camera, CheckNamesTheBadField) {
  Camera c;
  std::string error;
  EXPECT_TRUE(c.Check(&error)) << error;
  c.focal_px = 0.0;
  EXPECT_NE(CheckMessage(c).find("focal_px must be > 0 (got 0"), std::string::npos);
  c = Camera();
  c.width = 0;
  EXPECT_NE(CheckMessage(c).find("width must be > 0 (got 0)"), std::string::npos);
  c = Camera();
  c.height = -3;
  EXPECT_NE(CheckMessage(c).find("height must be > 0 (got -3)"), std::string::npos);
  c = Camera();
  c.target_m = c.position_m;
  EXPECT_NE(CheckMessage(c).find("position_m and target_m must differ"), std::string::npos);
  c = Camera();
  c.target_m = c.position_m + Vec3(0, -2, 0);  // looking straight down with up = +Y
  EXPECT_NE(CheckMessage(c).find("parallel to the viewing direction"), std::string::npos);
  c = Camera();
  c.far_m = c.near_m;
  EXPECT_NE(CheckMessage(c).find("far_m must be > near_m"), std::string::npos);
}

TEST(Camera, MakeLookAtCameraUsesTheVerticalFov) {
  const Camera c = MakeLookAtCamera(Vec3(0, 1, 3), Vec3(0, 1, 0), 640, 480, 90.0);
  EXPECT_NEAR(c.focal_px, 240.0, 1e-9);
  // The top edge of the image is 45 degrees above the axis.
  EXPECT_NEAR(c.Project(Vec3(0, 1 + 3.0, 0)).y(), 239.5 - 240.0, 1e-9);
}

}  // namespace
}  // namespace hgpt
