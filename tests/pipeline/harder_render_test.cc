// render-mocap's harder renders (pipeline/render_trial.h): a second walker
// changes the image but not the target's truth, and hides target points
// when it passes in front; the camera effects are deterministic per (seed,
// frame) and do what their options say.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

#include "core/mocap/asf_amc.h"
#include "pipeline/render_trial.h"
#include "tests/test_data.h"

namespace hgpt::pipeline {
namespace {

struct Rendered {
  TrialTruth truth;
  std::vector<cv::Mat> images;
};

// 35_02 from the side, 24 frames around the middle of the walk; with
// `second`, 07_01 walks the other way `depth_m` in front of (or behind) it
// (measured with render-mocap: 21 occluded points alone, 33 with 07_01 1.5 m
// in front, 21 with it 1.5 m behind).
Rendered Render(const Motion& target, const Motion* second, double depth_m) {
  RenderTrialOptions options;
  options.rig.view = {90.0, 10.0};
  options.rig.width = 200;
  options.rig.height = 150;
  options.rig.distance_m = 6.0;
  options.renderer.msaa_samples = 0;
  options.anchor_at_path_middle = true;
  options.first_frame = 20;
  options.max_frames = 24;
  options.second_motion = second;
  options.second.depth_offset_m = depth_m;
  options.second.delay_frames = -10;  // they cross in the middle of these frames
  BodyRenderer renderer(options.renderer);
  Rendered r;
  r.truth = RenderMocapTrial(target, 4, options, &renderer,
                             [&](const cv::Mat& image, const FrameTruth&) { r.images.push_back(image.clone()); });
  return r;
}

int CountOccluded(const TrialTruth& truth) {
  int n = 0;
  for (const FrameTruth& t : truth.frames)
    for (const TrackedPointTruth& p : t.points) n += p.occluded ? 1 : 0;
  return n;
}

TEST(HarderRender, SecondWalkerChangesTheImageNotTheTargetsTruth) {
  const Motion target =
      Subsample(ReadAmc(testing::DataPath("mocap/cmu/35_02.amc"), ReadAsf(testing::DataPath("mocap/cmu/35.asf"))), 30.0);
  const Motion other =
      Subsample(ReadAmc(testing::DataPath("mocap/cmu/07_01.amc"), ReadAsf(testing::DataPath("mocap/cmu/07.asf"))), 30.0);
  const Rendered alone = Render(target, nullptr, 0.0);
  const Rendered front = Render(target, &other, 1.5);
  const Rendered behind = Render(target, &other, -1.5);
  ASSERT_EQ(alone.truth.frames.size(), front.truth.frames.size());
  int changed = 0;
  for (size_t f = 0; f < alone.truth.frames.size(); ++f) {
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      EXPECT_EQ(alone.truth.frames[f].points[j].px, front.truth.frames[f].points[j].px);
      EXPECT_EQ(alone.truth.frames[f].view.theta_deg, behind.truth.frames[f].view.theta_deg);
    }
    changed += cv::norm(alone.images[f], front.images[f], cv::NORM_L1) > 0.0 ? 1 : 0;
  }
  // The second walker is in every frame (its path is centred on the target's).
  EXPECT_EQ(changed, static_cast<int>(alone.truth.frames.size()));
  // Passing in front it hides target points that the target alone does not
  // hide; passing behind it hides none of them.
  EXPECT_GT(CountOccluded(front.truth), CountOccluded(alone.truth));
  EXPECT_EQ(CountOccluded(behind.truth), CountOccluded(alone.truth));
}

TEST(HarderRender, CameraEffectsAreSeededPerFrameAndDoWhatTheySay) {
  const cv::Mat grey(40, 60, CV_8UC3, cv::Scalar(100, 100, 100));
  CameraEffectsOptions noise;
  noise.noise_sigma = 10.0;
  noise.seed = 5;
  ASSERT_TRUE(noise.Check(nullptr));
  cv::Mat a = grey.clone(), b = grey.clone(), c = grey.clone();
  ApplyCameraEffects(noise, 3, 30.0, &a);
  ApplyCameraEffects(noise, 3, 30.0, &b);
  ApplyCameraEffects(noise, 4, 30.0, &c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_L1), 0.0);  // the same (seed, frame): the same noise
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);  // another frame: other noise
  cv::Mat diff;
  a.convertTo(diff, CV_64FC3);
  diff -= cv::Scalar(100, 100, 100);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(stddev[0], 10.0, 0.6);  // 7200 draws
  EXPECT_NEAR(mean[0], 0.0, 0.5);

  // A quarter period in, the light is at its brightest: 1 + drift, warmer.
  CameraEffectsOptions light;
  light.light_drift = 0.3;
  light.light_period_s = 4.0;
  cv::Mat bright = grey.clone();
  ApplyCameraEffects(light, 30, 30.0, &bright);  // t = 1 s
  const cv::Vec3b px = bright.at<cv::Vec3b>(0, 0);
  EXPECT_NEAR(px[1], 130, 1);                     // green: 100 x 1.3
  EXPECT_NEAR(px[0], 130 * (1.0 - 0.06), 1);      // blue down by drift / 5
  EXPECT_NEAR(px[2], 130 * (1.0 + 0.06), 1);      // red up
  cv::Mat dark = grey.clone();
  ApplyCameraEffects(light, 90, 30.0, &dark);     // t = 3 s: the darkest
  EXPECT_NEAR(dark.at<cv::Vec3b>(0, 0)[1], 70, 1);

  CameraEffectsOptions bad;
  bad.light_drift = 1.5;
  EXPECT_FALSE(bad.Check(nullptr));
  cv::Mat grey1(4, 4, CV_8UC1);
  EXPECT_THROW(ApplyCameraEffects(noise, 0, 30.0, &grey1), std::invalid_argument);
}

}  // namespace
}  // namespace hgpt::pipeline
