#include "core/geometry/view_sphere.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/error.h"

namespace hgpt {
namespace {

TEST(ViewSphere, ProjectionRowsAreOrthonormalAndOrthogonalToViewDirection) {
  for (double theta = 0; theta < 360; theta += 37) {
    for (double phi = -90; phi <= 90; phi += 15) {
      const ViewAngles v{theta, phi};
      const Mat23 p = ProjectionRows(v);
      EXPECT_NEAR((p * p.transpose() - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-12);
      EXPECT_NEAR((p * ViewDirection(v)).norm(), 0.0, 1e-12);
    }
  }
}

TEST(ViewSphere, FrontViewSeesLeftOnTheImageRightAndUpAsNegativeV) {
  const ViewAngles front{0, 0};
  // The person's left (+X) appears on the image right when seen from the front.
  EXPECT_GT(ProjectWeakPerspective(front, 100, Vec3(1, 0, 0), Vec3::Zero())(0), 0);
  // Up (+Y) is towards the image top (negative v).
  EXPECT_LT(ProjectWeakPerspective(front, 100, Vec3(0, 1, 0), Vec3::Zero())(1), 0);
}

TEST(ViewSphere, OppositeAzimuthMirrorsTheHorizontalCoordinate) {
  const Vec3 p(0.3, 0.7, -0.2);
  for (double theta = 0; theta < 360; theta += 20) {
    const Vec2 a = ProjectWeakPerspective({theta, 0}, 50, p, Vec3::Zero());
    const Vec2 b = ProjectWeakPerspective({theta + 180, 0}, 50, p, Vec3::Zero());
    EXPECT_NEAR(a(0), -b(0), 1e-12);
    EXPECT_NEAR(a(1), b(1), 1e-12);
  }
}

TEST(ViewSphere, TopViewIgnoresHeight) {
  const ViewAngles top{30, 90};
  const Vec2 a = ProjectWeakPerspective(top, 10, Vec3(0.2, 0.0, 0.5), Vec3::Zero());
  const Vec2 b = ProjectWeakPerspective(top, 10, Vec3(0.2, 1.7, 0.5), Vec3::Zero());
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-12);
}

TEST(ViewSphere, ViewFromDirectionInvertsViewDirection) {
  for (double theta = 0; theta < 360; theta += 23) {
    for (double phi = -85; phi <= 85; phi += 17) {
      const ViewAngles v = ViewFromDirection(3.5 * ViewDirection({theta, phi}));
      EXPECT_NEAR(v.theta_deg, theta, 1e-9);
      EXPECT_NEAR(v.phi_deg, phi, 1e-9);
    }
  }
  EXPECT_DOUBLE_EQ(ViewFromDirection(Vec3(0, 2, 0)).phi_deg, 90.0);
  EXPECT_DOUBLE_EQ(ViewFromDirection(Vec3(0, 2, 0)).theta_deg, 0.0);
  EXPECT_DOUBLE_EQ(ViewFromDirection(Vec3::Zero()).phi_deg, 0.0);
}

TEST(ViewSphere, WrapAngles) {
  EXPECT_DOUBLE_EQ(WrapDeg360(-10), 350);
  EXPECT_DOUBLE_EQ(WrapDeg360(720), 0);
  EXPECT_DOUBLE_EQ(WrapDeg180(190), -170);
  EXPECT_DOUBLE_EQ(WrapDeg180(180), 180);
}

TEST(ViewGrid, PaperGridHas72By37ViewsAndNearestIsExactOnGrid) {
  ViewGrid grid;
  EXPECT_EQ(grid.NumTheta(), 72);
  EXPECT_EQ(grid.NumPhi(), 37);
  for (int k = 0; k < grid.Size(); k += 97) {
    const ViewAngles v = grid.View(k);
    EXPECT_LT(ViewDistanceDeg(grid.View(grid.Nearest(v)), v), 1e-9);
  }
  EXPECT_EQ(grid.View(grid.Nearest({181, 1})).theta_deg, 180);
  EXPECT_EQ(grid.View(grid.Nearest({358, -3})).theta_deg, 0);
  // Against a brute-force search over the whole grid.
  for (int n = 0; n < 200; ++n) {
    const ViewAngles v{n * 7.31, -90 + std::fmod(n * 3.77, 180.0)};
    double best = 1e9;
    for (int k = 0; k < grid.Size(); ++k) best = std::min(best, ViewDistanceDeg(v, grid.View(k)));
    EXPECT_NEAR(ViewDistanceDeg(v, grid.View(grid.Nearest(v))), best, 1e-9) << v.theta_deg << " " << v.phi_deg;
  }
}

TEST(ViewGrid, SingleViewGridWithOffset) {
  ViewGridOptions o;
  o.theta_step_deg = 360;
  o.theta_offset_deg = 180;
  o.phi_min_deg = o.phi_max_deg = 10;
  ViewGrid grid(o);
  ASSERT_EQ(grid.Size(), 1);
  EXPECT_DOUBLE_EQ(grid.View(0).theta_deg, 180);
  EXPECT_DOUBLE_EQ(grid.View(0).phi_deg, 10);
  EXPECT_EQ(grid.Nearest({3, 50}), 0);
  ViewGridOptions shifted;
  shifted.theta_step_deg = 30;
  shifted.theta_offset_deg = 15;
  ViewGrid g2(shifted);
  EXPECT_DOUBLE_EQ(g2.View(g2.Nearest({20, 0})).theta_deg, 15);
  EXPECT_DOUBLE_EQ(g2.View(g2.Nearest({359, 0})).theta_deg, 345);
}

TEST(ViewGrid, RejectsStepThatDoesNotDivide) {
  ViewGridOptions o;
  o.theta_step_deg = 7;
  std::string err;
  EXPECT_FALSE(o.Check(&err));
  EXPECT_NE(err.find("theta_step_deg"), std::string::npos);
  EXPECT_THROW(ViewGrid{o}, OptionsError);
}

}  // namespace
}  // namespace hgpt

#include "core/geometry/pinhole.h"

namespace hgpt {
namespace {

TEST(Pinhole, LookAtAgreesWithWeakPerspectiveNearTheTarget) {
  // A camera on the view sphere (front view, 10 degrees up) 20 m away: a
  // point 0.1 m from the pelvis projects like the weak perspective with
  // S = f / distance, within the perspective error.
  const ViewAngles v{30, 10};
  const Vec3 pelvis(1, 0.9, -2);
  const double dist = 20, f = 800;
  const PinholeCamera cam = PinholeCamera::LookAt(pelvis + dist * ViewDirection(v), pelvis, Vec3::UnitY(), f, 640, 480,
                                                  Vec2(320, 240));
  EXPECT_NEAR((cam.Project(pelvis) - Vec2(320, 240)).norm(), 0.0, 1e-9);
  const Vec3 p = pelvis + Vec3(0.05, 0.08, -0.03);
  const Vec2 weak = ProjectWeakPerspective(v, f / dist, p, pelvis) + Vec2(320, 240);
  EXPECT_NEAR((cam.Project(p) - weak).norm(), 0.0, 0.02);
}

TEST(Pinhole, RejectsDegenerateLookAt) {
  EXPECT_THROW(PinholeCamera::LookAt(Vec3(0, 5, 0), Vec3(0, 0, 0), Vec3::UnitY(), 500, 640, 480), std::invalid_argument);
  EXPECT_THROW(PinholeCamera::LookAt(Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3::UnitY(), 500, 640, 480), std::invalid_argument);
}

}  // namespace
}  // namespace hgpt
