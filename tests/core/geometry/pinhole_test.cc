// The core pinhole camera (core/geometry/pinhole.h): the projection equals
// the homogeneous K [R | -R c] reference, the look-at rule gives a rotation
// with the documented axes, the default principal point is the image centre.
#include "core/geometry/pinhole.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>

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

}  // namespace
}  // namespace hgpt
