// The one reprojection of an estimate (track's overlay and the GUI), and the
// GUI's compute thread without a window: an error on the worker reaches the
// thread that stops it.
#include "pipeline/gui_worker.h"

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/geometry/view_sphere.h"
#include "pipeline/reprojection.h"

namespace hgpt::pipeline {
namespace {

// The one reprojection against the closed form of weak perspective: at
// view (0, 0) the camera looks along -Z from +Z (view_sphere.h), so image u
// follows +X and v follows -Y, scaled by S, about the pelvis pixel.
TEST(Reprojection, FrontViewIsTheClosedForm) {
  SkeletonPose pose;
  pose.position_m = {Vec3(0.1, 0.9, 0.0), Vec3(0.3, 1.4, 0.2)};
  pose.tip_m = {Vec3(0.3, 1.4, 0.2), Vec3(-0.2, 0.5, 0.0)};
  const double s = 150.0;
  const Vec2 pelvis_px(300.0, 250.0);
  const ReprojectedBones b = ReprojectPose(pose, ViewAngles{0.0, 0.0}, s, pelvis_px);
  ASSERT_EQ(b.start_px.size(), 2u);
  ASSERT_EQ(b.tip_px.size(), 2u);
  for (size_t j = 0; j < 2; ++j) {
    const Vec3 d = pose.tip_m[j] - pose.position_m[0];
    EXPECT_NEAR(b.tip_px[j].x(), pelvis_px.x() + s * d.x(), 1e-9);
    EXPECT_NEAR(b.tip_px[j].y(), pelvis_px.y() - s * d.y(), 1e-9);
  }
  EXPECT_NEAR((b.start_px[0] - pelvis_px).norm(), 0.0, 1e-12);  // the pelvis lands on its anchor
}

// Turning the view about the vertical by 180 degrees mirrors u about the
// pelvis and keeps v (an invariance of the view sphere).
TEST(Reprojection, BackViewMirrorsTheFrontView) {
  SkeletonPose pose;
  pose.position_m = {Vec3::Zero()};
  pose.tip_m = {Vec3(0.4, -0.7, 0.1)};
  const Vec2 anchor(10.0, 20.0);
  const ReprojectedBones front = ReprojectPose(pose, ViewAngles{0.0, 0.0}, 100.0, anchor);
  const ReprojectedBones back = ReprojectPose(pose, ViewAngles{180.0, 0.0}, 100.0, anchor);
  EXPECT_NEAR(back.tip_px[0].x() - anchor.x(), -(front.tip_px[0].x() - anchor.x()), 1e-9);
  EXPECT_NEAR(back.tip_px[0].y(), front.tip_px[0].y(), 1e-9);
}

// One rule for the anchor: the observed pelvis, else the silhouette's
// centroid when a person was found, else nothing to draw.
TEST(Reprojection, PelvisAnchorRule) {
  vision::Detection d;
  d.report.status = vision::DetectionStatus::kNoPerson;
  EXPECT_FALSE(PelvisAnchorPx(d).has_value());
  d.report.status = vision::DetectionStatus::kOk;
  d.report.centroid_px = cv::Point2d(40.0, 50.0);
  ASSERT_TRUE(PelvisAnchorPx(d).has_value());
  EXPECT_EQ(*PelvisAnchorPx(d), Vec2(40.0, 50.0));
  d.observation.visible[kPelvisIndex] = true;
  d.observation.points_px[kPelvisIndex] = Vec2(41.0, 61.0);
  EXPECT_EQ(*PelvisAnchorPx(d), Vec2(41.0, 61.0));
}

TEST(GuiWorker, ErrorOnTheWorkerIsRethrownByStop) {
  const HierarchicalModelSet models;
  DemoClipOptions demo;
  demo.asf = "/nonexistent/07.asf";
  demo.amc = "/nonexistent/07_01.amc";
  GuiWorker worker(models, TrackerKind::kHierarchical, MakeDemoClip(demo), GuiControls{});
  worker.Start();
  EXPECT_THROW(worker.Stop(), InputError);
  EXPECT_TRUE(worker.Failed());
}

TEST(GuiWorker, RejectsBadSettings) {
  const HierarchicalModelSet models;
  GuiControls bad;
  bad.settings.tracker.num_particles = 0;
  EXPECT_THROW(GuiWorker(models, TrackerKind::kHierarchical, MakeVideoClip("/nonexistent.mp4"), bad), OptionsError);
}

}  // namespace
}  // namespace hgpt::pipeline
