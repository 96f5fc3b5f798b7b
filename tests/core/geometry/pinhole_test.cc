// The core pinhole camera (core/geometry/pinhole.h): the projection equals
// the homogeneous K [R | -R c] reference, the look-at rule gives a rotation
// with the documented axes, the default principal point is the image centre;
// the virtual camera along a ray sees a body off the axis as the view
// sphere's weak perspective does (docs/design.md: The camera along the ray).
#include "core/geometry/pinhole.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "core/geometry/view_sphere.h"

namespace hgpt {
namespace {

TEST(PinholeCamera, DefaultPrincipalPointIsTheImageCentre) {
  PinholeCamera camera;
  EXPECT_EQ(camera.PrincipalPoint(), Vec2(319.5, 239.5));
  EXPECT_EQ(camera.PrincipalPoint(), ImageCentrePx(camera.width, camera.height));
  camera.width = 321;
  camera.height = 200;
  EXPECT_EQ(camera.PrincipalPoint(), Vec2(160.0, 99.5));  // follows the size
  camera.principal_point_px = Vec2(10.0, 20.0);
  EXPECT_EQ(camera.PrincipalPoint(), Vec2(10.0, 20.0));
}

TEST(PinholeCamera, LookAtRotationHasTheDocumentedAxes) {
  const Vec3 position(2.0, 1.5, 4.0), target(-0.5, 0.8, 0.3), up(0.1, 1.0, -0.2);
  const Mat3 r = LookAtRotation(position, target, up);
  EXPECT_LT((r * r.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((r.row(2).transpose() - (target - position).normalized()).norm(), 1e-12);  // forward
  EXPECT_NEAR(r.row(0).dot(up), 0.0, 1e-12);                                           // right is level
  EXPECT_LT(r.row(1).dot(up), 0.0);                                                    // down is against up
  const PinholeCamera camera = PinholeCamera::LookAt(position, target, up, 700.0, 640, 480);
  EXPECT_EQ(camera.camera_from_world, r);
  EXPECT_LT((camera.Project(target) - camera.PrincipalPoint()).norm(), 1e-9);
}

TEST(PinholeCamera, ProjectEqualsTheHomogeneousReference) {
  PinholeCamera camera =
      PinholeCamera::LookAt(Vec3(1.0, 1.6, 4.0), Vec3(0.0, 0.9, 0.0), Vec3::UnitY(), 520.0, 320, 200,
                            Vec2(170.25, 93.5));
  ASSERT_TRUE(camera.Check(nullptr));
  Eigen::Matrix<double, 3, 4> rt;
  rt.leftCols<3>() = camera.camera_from_world;
  rt.col(3) = -camera.camera_from_world * camera.position_m;
  const Eigen::Matrix<double, 3, 4> p = camera.Intrinsics() * rt;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 x = Vec3(0.0, 0.9, 0.0) + Vec3(u(rng), u(rng), u(rng));
    const Vec3 h = p * x.homogeneous();
    EXPECT_LT((camera.Project(x) - h.head<2>() / h.z()).norm(), 1e-9);
    EXPECT_NEAR(camera.Depth(x), h.z(), 1e-12);
    EXPECT_NEAR(camera.Depth(x), camera.ToCamera(x).z(), 1e-12);
    EXPECT_LT((camera.RayDirection(camera.Project(x)) - (x - camera.position_m).normalized()).norm(), 1e-12);
  }
  Vec2 px(-7, -7);
  EXPECT_FALSE(camera.ProjectIfInFront(camera.position_m - camera.camera_from_world.row(2).transpose(), 0.05, &px));
  EXPECT_EQ(px, Vec2(-7, -7));
  EXPECT_TRUE(camera.ProjectIfInFront(Vec3(0.0, 0.9, 0.0), 0.05, &px));
  EXPECT_EQ(px, camera.Project(Vec3(0.0, 0.9, 0.0)));
  EXPECT_TRUE(camera.InImage(Vec2(-0.5, 199.4)));
  EXPECT_FALSE(camera.InImage(Vec2(319.5, 10.0)));
}

TEST(PinholeCamera, CheckAndLookAtNameTheBadValue) {
  std::string error;
  PinholeCamera camera;
  EXPECT_TRUE(camera.Check(&error)) << error;
  camera.focal_px = -1.0;
  EXPECT_FALSE(camera.Check(&error));
  EXPECT_NE(error.find("focal_px must be > 0 (got -1"), std::string::npos) << error;
  camera = PinholeCamera();
  camera.camera_from_world(0, 1) = 0.5;
  EXPECT_FALSE(camera.Check(&error));
  EXPECT_NE(error.find("camera_from_world must be a rotation"), std::string::npos) << error;
  EXPECT_FALSE(CheckLookAt(Vec3(0, 5, 0), Vec3(0, 0, 0), Vec3::UnitY(), &error));
  EXPECT_NE(error.find("parallel to the viewing direction"), std::string::npos) << error;
  try {
    PinholeCamera::LookAt(Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3::UnitY(), 500, 640, 480);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("position_m and target_m must differ"), std::string::npos) << e.what();
  }
}

TEST(RayCamera, TheLevelUpShowsTheElevationAndHasNoRoll) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> off(-0.8, 0.8), phi(-60.0, 60.0);
  for (int k = 0; k < 50; ++k) {
    const Vec3 ray(off(rng), off(rng), 1.0);
    const double p = phi(rng);
    const Vec3 up = LevelCameraUp(ray, p);
    EXPECT_NEAR(up.norm(), 1.0, 1e-12);
    EXPECT_EQ(up.x(), 0.0);  // level: the camera's x axis is horizontal
    // The elevation when some pitch reaches it, else the nearest one reached.
    const Vec3 r = ray.normalized();
    const double reach = std::hypot(r.y(), r.z()), wanted = std::sin(p * M_PI / 180.0);
    EXPECT_NEAR(up.dot(-r), std::clamp(wanted, -reach, reach), 1e-12) << "ray " << ray.transpose() << " phi " << p;
  }
  // On the axis the pitch is the elevation itself.
  EXPECT_LT((LevelCameraUp(Vec3(0, 0, 1), 30.0) - Vec3(0.0, -std::cos(M_PI / 6), -std::sin(M_PI / 6))).norm(), 1e-12);
}

TEST(RayCamera, MapsTheAnchorToThePrincipalPointAndRoundTrips) {
  const Vec2 c(640.0, 360.0);
  const RayCamera camera(900.0, c, Vec2(1150.0, 80.0), 25.0);
  Vec2 v, back;
  ASSERT_TRUE(camera.ToVirtual(Vec2(1150.0, 80.0), &v));
  EXPECT_LT((v - c).norm(), 1e-9);
  EXPECT_NEAR(camera.ray_length(), std::hypot(1.0, std::hypot(510.0, 280.0) / 900.0), 1e-12);
  for (const Vec2& px : {Vec2(0, 0), Vec2(1279, 719), Vec2(700, 500), Vec2(1200, 40)}) {
    ASSERT_TRUE(camera.ToVirtual(px, &v));
    ASSERT_TRUE(camera.FromVirtual(v, &back));
    EXPECT_LT((back - px).norm(), 1e-9) << px.transpose();
  }
  // A ray at 90 degrees or more from the anchor's has no virtual pixel.
  const RayCamera wide(100.0, c, Vec2(640.0 + 1000.0, 360.0), 0.0);
  EXPECT_FALSE(wide.ToVirtual(Vec2(640.0 - 1000.0, 360.0), &v));
  EXPECT_THROW(RayCamera(0.0, c, c, 0.0), std::invalid_argument);
  EXPECT_THROW(RayCamera(500.0, c, Vec2(std::nan(""), 0.0), 0.0), std::invalid_argument);
}

TEST(RayCamera, SeesABodyOffTheAxisAsWeakPerspectiveAlongTheRay) {
  // A level camera 4 m up, looking down at a floor point: pelvises far off
  // its axis. Points on the plane through the pelvis at right angles to the
  // ray are at one distance D along it, so the virtual camera sees them
  // exactly as the view sphere's weak perspective at S = f / D does, with
  // the view the pelvis sees the camera from. The real image does not.
  const PinholeCamera camera =
      PinholeCamera::LookAt(Vec3(0.0, 4.0, -6.0), Vec3(0.0, 0.9, 0.0), Vec3::UnitY(), 700.0, 1280, 720);
  double real_error = 0.0;
  for (const Vec3& pelvis : {Vec3(3.0, 0.9, 1.0), Vec3(-3.5, 0.9, -1.0), Vec3(1.0, 0.9, 4.0), Vec3(-2.0, 0.9, 2.5)}) {
    const Vec3 to_camera = camera.position_m - pelvis;
    const double distance = to_camera.norm();
    const ViewAngles view = ViewFromDirection(to_camera);
    const Vec2 anchor = camera.Project(pelvis);
    const RayCamera virtual_camera(camera.focal_px, camera.PrincipalPoint(), anchor, view.phi_deg);
    const Vec3 e1 = to_camera.cross(Vec3::UnitY()).normalized(), e2 = to_camera.normalized().cross(e1);
    for (const Vec2& ab : {Vec2(0.5, 0.0), Vec2(0.0, 0.8), Vec2(-0.4, -0.7), Vec2(0.3, 0.6)}) {
      const Vec3 q = pelvis + ab.x() * e1 + ab.y() * e2;
      const Vec2 weak = ProjectWeakPerspective(view, camera.focal_px / distance, q, pelvis);
      Vec2 seen;
      ASSERT_TRUE(virtual_camera.ToVirtual(camera.Project(q), &seen));
      EXPECT_LT((seen - camera.PrincipalPoint() - weak).norm(), 1e-6) << "pelvis " << pelvis.transpose();
      real_error = std::max(real_error, (camera.Project(q) - anchor - weak).norm());
    }
  }
  EXPECT_GT(real_error, 10.0) << "the real image is nearly weak perspective";
}

}  // namespace
}  // namespace hgpt
