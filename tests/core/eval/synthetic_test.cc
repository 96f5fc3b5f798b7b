// The synthetic static camera (core/eval/synthetic.h): it observes only what
// falls in its image, can be anchored at the clip's middle frame, and can
// back away until it frames the whole path. Checked against the camera's own
// projection of the clip's true points.
#include "core/eval/synthetic.h"

#include <gtest/gtest.h>

#include "core/mocap/asf_amc.h"
#include "core/mocap/extremities.h"
#include "core/mocap/features.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

const Motion& Walk() {
  static const Motion m = [] {
    const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    return Subsample(ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk), 30.0);
  }();
  return m;
}

SyntheticOptions Static(double theta) {
  SyntheticOptions o;
  o.camera = SyntheticCameraKind::kStaticCamera;
  o.view = {theta, 10.0};
  o.distance_m = 4.0;
  o.focal_px = 800.0;
  return o;
}

// Whether the camera sees each true point, by its own projection.
bool Sees(const SyntheticClip& clip, const Vec3& p, const SyntheticOptions& o) {
  const Vec2 q = clip.camera.Project(p);
  return clip.camera.ToCamera(p).z() >= 0.05 && q.x() >= -0.5 && q.y() >= -0.5 && q.x() < o.image_width - 0.5 &&
         q.y() < o.image_height - 0.5;
}

int HiddenPoints(const SyntheticClip& clip, const SyntheticOptions& o) {
  const ExtremityJoints joints = FindExtremityJoints(clip.motion.skeleton);
  SkeletonPose pose;
  int hidden = 0;
  for (size_t n = 0; n < clip.observations.frames.size(); ++n) {
    const FrameObservation& obs = clip.observations.frames[n];
    clip.motion.skeleton.ForwardKinematics(clip.motion.frames.row(static_cast<int>(n)).transpose(), &pose);
    const auto p = ExtremityPositions(pose, joints);
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      const bool seen = Sees(clip, p.col(j), o);
      EXPECT_EQ(obs.visible[j], seen) << "frame " << n << " point " << j;
      if (seen) {
        EXPECT_NEAR((obs.points_px[j] - clip.camera.Project(p.col(j))).norm(), 0.0, 1e-9);
      } else {
        EXPECT_EQ(obs.points_px[j], Vec2::Zero());
        EXPECT_EQ(obs.confidence[j], 0.0);
        ++hidden;
      }
    }
  }
  return hidden;
}

TEST(SyntheticStaticCamera, ObservesOnlyWhatFallsInItsImage) {
  // Seen from the side at 4 m, the walker crosses the 640-pixel image (half
  // width 1.6 m at that distance) in well under 60 frames.
  const SyntheticOptions o = Static(90.0);
  const SyntheticClip clip = MakeSyntheticClip(Walk(), 0, 60, o);
  EXPECT_GT(HiddenPoints(clip, o), 6 * 10);
  EXPECT_TRUE(clip.observations.frames[0].visible[kPelvisIndex]);
}

TEST(SyntheticStaticCamera, APathMiddleAnchorPutsTheMiddleFrameAtTheView) {
  SyntheticOptions o = Static(60.0);
  o.static_anchor = StaticAnchor::kPathMiddle;
  const SyntheticClip clip = MakeSyntheticClip(Walk(), 0, 40, o);
  const FrameObservation& middle = clip.observations.frames[20];
  ASSERT_TRUE(middle.visible[kPelvisIndex]);
  EXPECT_NEAR((middle.points_px[kPelvisIndex] - Vec2(319.5, 239.5)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(clip.true_views[20].theta_deg, 60.0, 1e-6);
  EXPECT_NEAR(clip.true_views[20].phi_deg, 10.0, 1e-6);
  const FeatureSet f = ExtractFeatures(clip.motion);
  EXPECT_NEAR((clip.camera.position_m - f.root[20].position_m).norm(), 4.0, 1e-9);
}

TEST(SyntheticStaticCamera, FramingTheWholePathBacksAwayOnlyAsFarAsNeeded) {
  // From the path's middle at 2.5 m a side view does not hold 60 frames of
  // walk, nor the body's height (1.5 m of image at that distance).
  SyntheticOptions o = Static(90.0);
  o.distance_m = 2.5;
  o.static_anchor = StaticAnchor::kPathMiddle;
  o.frame_whole_path = true;
  const SyntheticClip whole = MakeSyntheticClip(Walk(), 0, 60, o);
  EXPECT_EQ(HiddenPoints(whole, o), 0);
  const FeatureSet f = ExtractFeatures(whole.motion);
  const double d = (whole.camera.position_m - f.root[30].position_m).norm();
  EXPECT_GT(d, 2.5);
  // One 5 % step nearer, some point would fall outside the image.
  SyntheticOptions nearer = o;
  nearer.frame_whole_path = false;
  nearer.distance_m = d / 1.05;
  EXPECT_GT(HiddenPoints(MakeSyntheticClip(Walk(), 0, 60, nearer), nearer), 0);
  // A short clip that fits at 4 m stays there.
  SyntheticOptions at4 = o;
  at4.distance_m = 4.0;
  const SyntheticClip short_clip = MakeSyntheticClip(Walk(), 0, 6, at4);
  EXPECT_EQ(HiddenPoints(short_clip, at4), 0);
  EXPECT_NEAR((short_clip.camera.position_m - ExtractFeatures(short_clip.motion).root[3].position_m).norm(), 4.0,
              1e-9);
}

}  // namespace
}  // namespace hgpt
