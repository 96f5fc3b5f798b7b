// The silhouette detector (vision/silhouette_detector.h) on frames of the off-screen
// renderer (render/, through app/render_trial.h): an unseen CMU walk (35_02)
// seen by a static camera from eleven views (eight azimuths at 10 degrees of
// elevation, two at 35, one on a checker background), and for the pelvis
// from the sixteen of eight azimuths at elevations 0 and 30, after the
// empty scene has trained the background model. The truth is the renderer's
// own projection of the tracked points (render/ground_truth.h), so the bound
// is on what the detector adds: silhouette, star skeleton, labels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/render_trial.h"
#include "core/eval/metrics.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/features.h"
#include "core/tracking/observation.h"
#include "tests/test_data.h"
#include "vision/silhouette_detector.h"

namespace hgpt::pipeline {
namespace {

constexpr int kWarmup = 20;  // empty frames for the background model
constexpr int kWalkFrames = 36;

// The detector's pelvis against the renderer's (the skeleton's root, where
// the detector aims; docs/detector.md: Pelvis from the shape), as a share of
// the frame's true height (head top to the farther foot tip).
struct PelvisScore {
  double sum_height = 0.0;     // sum of |detected - true| / height
  double max_height = 0.0;
  double sum_dv_height = 0.0;  // sum of (detected - true).v / height: + is low
  int scored = 0;              // frames with both pelvises and a true height
  int truth_frames = 0;        // frames whose true pelvis and height are in the image
  double Mean() const { return scored > 0 ? sum_height / scored : 0.0; }
  double MeanDv() const { return scored > 0 ? sum_dv_height / scored : 0.0; }
};

struct ViewScore {
  ViewAngles view;
  int background_height_px = 0;
  DetectionError error;
  PelvisScore pelvis;
  int frames_with_person = 0;
  int frames = 0;
};

void AccumulatePelvisError(const FrameObservation& detected, const FrameObservation& truth, PelvisScore* score) {
  const std::optional<double> height = ObservedBodyHeightPx(truth);
  if (!truth.visible[kPelvisIndex] || !height || !(*height > 0.0)) return;
  ++score->truth_frames;
  if (!detected.visible[kPelvisIndex]) return;
  const Vec2 d = detected.points_px[kPelvisIndex] - truth.points_px[kPelvisIndex];
  score->sum_height += d.norm() / *height;
  score->max_height = std::max(score->max_height, d.norm() / *height);
  score->sum_dv_height += d.y() / *height;
  ++score->scored;
}

const Motion& TestWalk() {
  static const Motion walk = [] {
    const Skeleton skeleton = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    return Subsample(ReadAmc(testing::DataPath("mocap/cmu/35_02.amc"), skeleton), 30.0);
  }();
  return walk;
}

// Renders the walk at `view` (static camera at the middle of the path) and
// runs the detector on the empty scene, then on every walk frame, once for
// each background model height.
std::vector<ViewScore> DetectAtView(const ViewAngles& view, BackgroundKind background,
                                    const std::vector<int>& background_heights) {
  RenderTrialOptions options;
  options.rig.view = view;
  options.rig.distance_m = 4.5;
  options.anchor_at_path_middle = true;
  options.max_frames = kWalkFrames;
  options.renderer.msaa_samples = 2;
  options.renderer.background = background;
  BodyRenderer renderer(options.renderer);
  std::vector<cv::Mat> images;
  const TrialTruth truth = RenderMocapTrial(TestWalk(), 4, options, &renderer,
                                            [&](const cv::Mat& image, const FrameTruth&) { images.push_back(image.clone()); });
  const ObservationSequence truth_points = ToObservations(truth);

  const cv::Mat empty = renderer.Render(BodyDrawList{}, truth.frames.front().camera);
  std::vector<ViewScore> scores;
  for (const int background_height : background_heights) {
    vision::DetectorOptions detector_options;
    detector_options.warmup_frames = kWarmup;
    detector_options.background_height_px = background_height;
    vision::SilhouetteDetector detector(detector_options);
    for (int i = 0; i < kWarmup; ++i) {
      const vision::Detection d = detector.Detect(empty, i);
      EXPECT_EQ(d.report.status, vision::DetectionStatus::kWarmingUp);
    }
    ViewScore score;
    score.view = view;
    score.background_height_px = background_height;
    for (size_t i = 0; i < images.size(); ++i) {
      const vision::Detection d = detector.Detect(images[i], kWarmup + i);
      ++score.frames;
      if (d.report.status == vision::DetectionStatus::kOk) ++score.frames_with_person;
      AccumulateDetectionError(d.observation, truth_points.frames[i], &score.error);
      AccumulatePelvisError(d.observation, truth_points.frames[i], &score.pelvis);
    }
    scores.push_back(score);
  }
  return scores;
}

// The bounds, from the figures measured when this test was written (printed
// below; 640x480, the walker about 190 px tall), for the background model
// at the working size (height 0): mean error of the matched points under
// 10 px (measured 4.3-7.2), no point beyond 50 px (measured up to 38: a hand
// hanging inside the silhouette in the back view, where the nearest contour
// maximum is the hip), at least 55 % of the points in the image found
// (measured 62-77 %; hands in front of the body are no contour maxima), and
// a person in every frame. Before the detector kept hands away from the head
// (hand_min_distance_from_head), a shoulder corner was labelled a hand in the
// front and back views: 9.1 and 11.2 px mean, 79 and 110 px max.
// At the default height (240 rows, half size) the same but for the largest
// error, under 80 px (measured 68 in one front-view frame, where the forearm
// swung out beside the body blends into the floor at half size and the
// elbow is taken for the hand; docs/detector.md: Working size).
TEST(DetectorOnRenderedFrames, ExtremityErrorIsBoundedAtEveryView) {
  const int default_height = vision::DetectorOptions{}.background_height_px;
  ASSERT_EQ(default_height, 240);  // the bound below was measured there
  std::vector<ViewScore> scores;
  const auto add = [&](const ViewAngles& view, BackgroundKind background) {
    for (ViewScore& s : DetectAtView(view, background, {0, default_height})) scores.push_back(s);
  };
  for (const double theta : {0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0}) add({theta, 10.0}, BackgroundKind::kPlain);
  for (const double theta : {30.0, 200.0}) add({theta, 35.0}, BackgroundKind::kPlain);
  add({120.0, 10.0}, BackgroundKind::kChecker);
  std::printf("  view (theta, phi)  bg rows   mean px   max px   found   spurious   person frames\n");
  for (const ViewScore& s : scores) {
    std::printf("  (%5.0f, %3.0f)      %7d  %7.2f  %7.1f   %4.0f%%   %8d   %d/%d\n", s.view.theta_deg, s.view.phi_deg,
                s.background_height_px, s.error.MeanPx(), s.error.max_px, 100.0 * s.error.Recall(), s.error.spurious,
                s.frames_with_person, s.frames);
  }
  for (const ViewScore& s : scores) {
    SCOPED_TRACE("view (" + std::to_string(s.view.theta_deg) + ", " + std::to_string(s.view.phi_deg) +
                 "), background rows " + std::to_string(s.background_height_px));
    EXPECT_EQ(s.frames_with_person, s.frames);
    EXPECT_LT(s.error.MeanPx(), 10.0);
    EXPECT_LT(s.error.max_px, s.background_height_px == 0 ? 50.0 : 80.0);
    EXPECT_GT(s.error.Recall(), 0.55);
    EXPECT_LE(s.error.spurious, 2);  // points reported where the truth has none in the image (measured 0)
  }
}

// The pelvis bias at the eight azimuths and two elevations of
// docs/detector.md: Pelvis from the shape, the detector at its default
// working size. The bounds are the product's goal, a pelvis within 0.05 of
// the body height: each view's mean under it (measured 0.013-0.041, the
// largest at (270, 30)), the mean over every view under 0.035 (measured
// 0.026), and no frame beyond 0.08 (measured up to 0.061). The fixed height
// fraction sits low at elevation 0 (dv +0.005 to +0.020 of the height) and
// high at 30 degrees (-0.018 to -0.036 at five of the eight azimuths): one
// fraction for every view is a compromise the camera's elevation moves.
TEST(DetectorOnRenderedFrames, PelvisIsWithinAShareOfTheHeightAtEveryView) {
  const int default_height = vision::DetectorOptions{}.background_height_px;
  std::vector<ViewScore> scores;
  for (const double phi : {0.0, 30.0})
    for (const double theta : {0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0})
      for (ViewScore& s : DetectAtView({theta, phi}, BackgroundKind::kPlain, {default_height})) scores.push_back(s);
  std::printf("  view (theta, phi)  pelvis mean / h   max / h   dv / h (+ low)   scored\n");
  PelvisScore all;
  for (const ViewScore& s : scores) {
    std::printf("  (%5.0f, %3.0f)      %10.4f  %9.4f  %14.4f   %d/%d\n", s.view.theta_deg, s.view.phi_deg, s.pelvis.Mean(),
                s.pelvis.max_height, s.pelvis.MeanDv(), s.pelvis.scored, s.pelvis.truth_frames);
    all.sum_height += s.pelvis.sum_height;
    all.sum_dv_height += s.pelvis.sum_dv_height;
    all.scored += s.pelvis.scored;
    all.truth_frames += s.pelvis.truth_frames;
  }
  std::printf("  all views          %10.4f              %14.4f   %d/%d\n", all.Mean(), all.MeanDv(), all.scored,
              all.truth_frames);
  for (const ViewScore& s : scores) {
    SCOPED_TRACE("view (" + std::to_string(s.view.theta_deg) + ", " + std::to_string(s.view.phi_deg) + ")");
    EXPECT_EQ(s.pelvis.truth_frames, s.frames);
    EXPECT_EQ(s.pelvis.scored, s.pelvis.truth_frames);  // a pelvis in every frame
    EXPECT_LT(s.pelvis.Mean(), 0.05);
    EXPECT_LT(s.pelvis.max_height, 0.08);
  }
  EXPECT_LT(all.Mean(), 0.035);
}

// A second walker crosses the target (render-mocap --second-amc): 07_01,
// in its own colours, walks the other way 1.5 m in front of 35_02 (larger in
// the image) or behind it, seen from the side. The detector is given the
// target's first pelvis as its target point.
struct CrossingScore {
  int frames = 0;
  int reported = 0;   // frames with points
  int person_on = 0;  // of those, the reported head and pelvis are the target's
  int all_on = 0;     // ... and every other reported point is on the target too
  int withheld = 0;   // no point (the target merged with the other person)
};

const Motion& SecondWalk() {
  static const Motion walk = [] {
    const Skeleton skeleton = ReadAsf(testing::DataPath("mocap/cmu/07.asf"));
    return Subsample(ReadAmc(testing::DataPath("mocap/cmu/07_01.amc"), skeleton), 30.0);
  }();
  return walk;
}

CrossingScore CrossAndDetect(double depth_m, bool follow_target) {
  RenderTrialOptions options;
  options.rig.view = {90.0, 10.0};
  options.rig.distance_m = 6.0;
  options.anchor_at_path_middle = true;
  options.max_frames = 90;
  options.renderer.msaa_samples = 2;
  options.second_motion = &SecondWalk();
  options.second.depth_offset_m = depth_m;
  BodyRenderer renderer(options.renderer);
  std::vector<cv::Mat> images;
  const TrialTruth truth = RenderMocapTrial(TestWalk(), 4, options, &renderer,
                                            [&](const cv::Mat& image, const FrameTruth&) { images.push_back(image.clone()); });
  const cv::Mat empty = renderer.Render(BodyDrawList{}, truth.frames.front().camera);
  vision::DetectorOptions detector_options;
  detector_options.follow_target = follow_target;
  const Vec2 start = truth.frames.front().points[kPelvisIndex].px;
  detector_options.target_x_px = start.x();
  detector_options.target_y_px = start.y();
  vision::SilhouetteDetector detector(detector_options);
  detector.SeedBackground(empty);
  CrossingScore score;
  for (size_t i = 0; i < images.size(); ++i) {
    const vision::Detection d = detector.Detect(images[i], i);
    const TrackedPointsTruth& t = truth.frames[i].points;
    const double height = (t[kHeadIndex].px - 0.5 * (t[kLeftFootIndex].px + t[kRightFootIndex].px)).norm();
    ++score.frames;
    const FrameObservation& o = d.observation;
    if (o.NumVisibleExtremities() == 0 && !o.visible[kPelvisIndex]) {
      ++score.withheld;
      continue;
    }
    // On the target: its head and pelvis, when reported, within a fifth of
    // the target's height of its own; all on it: also every other reported
    // point inside the box of the target's true points grown by that much.
    // The second walker's points are a body length or more away until the
    // two overlap, and then the detector should withhold them.
    const double margin = 0.2 * height;
    double u0 = t[0].px.x(), u1 = u0, v0 = t[0].px.y(), v1 = v0;
    for (const TrackedPointTruth& p : t) {
      u0 = std::min(u0, p.px.x());
      u1 = std::max(u1, p.px.x());
      v0 = std::min(v0, p.px.y());
      v1 = std::max(v1, p.px.y());
    }
    bool person = true, all = true;
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      if (!o.visible[j]) continue;
      const Vec2& q = o.points_px[j];
      all = all && q.x() > u0 - margin && q.x() < u1 + margin && q.y() > v0 - margin && q.y() < v1 + margin;
      if (j == kHeadIndex || j == kPelvisIndex) person = person && (q - t[j].px).norm() < margin;
    }
    ++score.reported;
    score.person_on += person ? 1 : 0;
    score.all_on += person && all ? 1 : 0;
  }
  std::printf("  second walker %+.1f m, %s: %d frames, %d with points: head and pelvis on the target in %d, every "
              "point in %d; %d withheld\n",
              depth_m, follow_target ? "followed" : "largest blob", score.frames, score.reported, score.person_on,
              score.all_on, score.withheld);
  return score;
}

// The goal is the target's points on the target in 98 % of the
// frames. Measured: in front, 74 frames with points, every point on the
// target in all 74 (16 withheld while merged). Behind, 83 frames with points
// and the head and pelvis the target's in all 83, but in 7 (frames 43-49)
// a hand is the second walker's: while he passes behind, the joined blob is
// not held merged, and his hand beside the target's hips, 34-70 px outside
// the target's box, is taken for the target's. That case misses the goal
// (76 of 83, 92 %); its bound, 90 %, is just under what was measured, so
// that it cannot get worse unseen.
TEST(DetectorOnRenderedFrames, KeepsTheTargetWhileASecondWalkerCrossesInFrontAndBehind) {
  const CrossingScore front = CrossAndDetect(1.5, true);
  EXPECT_GE(front.all_on, 0.98 * front.reported);
  EXPECT_GE(front.reported, 0.7 * front.frames);  // not kept by withholding the points
  const CrossingScore behind = CrossAndDetect(-1.5, true);
  EXPECT_GE(behind.person_on, 0.98 * behind.reported);
  EXPECT_GE(behind.all_on, 0.9 * behind.reported);
  EXPECT_GE(behind.reported, 0.7 * behind.frames);
}

TEST(DetectorOnRenderedFrames, TheLargestBlobRuleLosesTheTargetToTheNearerWalker) {
  const CrossingScore s = CrossAndDetect(1.5, false);
  EXPECT_LT(s.person_on, 0.5 * s.reported);
}

TEST(DetectorOnRenderedFrames, EmptySceneReportsNoPerson) {
  RenderTrialOptions options;
  options.rig.view = {45.0, 10.0};
  options.max_frames = 1;
  BodyRenderer renderer(options.renderer);
  const TrialTruth truth = RenderMocapTrial(TestWalk(), 4, options, &renderer, {});
  const cv::Mat empty = renderer.Render(BodyDrawList{}, truth.frames.front().camera);
  vision::DetectorOptions detector_options;
  detector_options.warmup_frames = kWarmup;
  vision::SilhouetteDetector detector(detector_options);
  for (int i = 0; i < kWarmup + 10; ++i) {
    const vision::Detection d = detector.Detect(empty, i);
    if (i < kWarmup) continue;
    EXPECT_EQ(d.report.status, vision::DetectionStatus::kNoPerson) << "frame " << i;
    EXPECT_EQ(d.report.num_blobs, 0);
    for (int j = 0; j < kNumTrackedPoints; ++j) EXPECT_FALSE(d.observation.visible[j]) << "point " << j;
  }
}

}  // namespace
}  // namespace hgpt::pipeline
