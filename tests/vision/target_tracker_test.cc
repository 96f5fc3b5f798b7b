// One person, followed (vision/target_tracker.h): a second, larger person in
// other colours crosses in front of and behind the target; the detector stays
// on the target.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <string>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "tests/vision/synthetic_figure.h"
#include "vision/silhouette_detector.h"

namespace hgpt::vision {
namespace {

using testing::DrawStickFigure;
using testing::StickPose;

constexpr int kWidth = 400, kHeight = 240, kFrames = 90;

cv::Mat Scene() {
  cv::Mat scene(kHeight, kWidth, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(scene, cv::RNG::UNIFORM, cv::Scalar(110, 110, 110), cv::Scalar(160, 160, 160));
  cv::GaussianBlur(scene, scene, cv::Size(5, 5), 1.5);
  return scene;
}

StickPose Walker(double hip_x, double height, int f) {
  StickPose pose;
  pose.height = height;
  pose.hip = {hip_x, 225.0 - 0.53 * height};
  const double swing = 18.0 * std::sin(f * 0.35);
  pose.left_leg_deg = -swing;
  pose.right_leg_deg = swing;
  pose.left_arm_deg = swing;
  pose.right_arm_deg = -swing;
  return pose;
}

// Frame f: the target (blue, 120 px) walks right, the intruder (green,
// 150 px, larger) walks left and passes in front of it (`in_front`) or
// behind it around frame 45. *target_centroid: the centroid of the target's
// own drawn pixels; *intruder_centroid the intruder's.
cv::Mat CrossingFrame(const cv::Mat& scene, int f, bool in_front, cv::Point2d* target_centroid,
                      cv::Point2d* intruder_centroid) {
  cv::Mat frame = scene.clone();
  const StickPose target = Walker(60.0 + 3.0 * f, 120, f);
  const StickPose intruder = Walker(340.0 - 3.2 * f, 150, f + 7);
  const cv::Scalar blue(200, 70, 30), green(40, 170, 40);
  if (in_front) {
    DrawStickFigure(frame, target, blue);
    DrawStickFigure(frame, intruder, green);
  } else {
    DrawStickFigure(frame, intruder, green);
    DrawStickFigure(frame, target, blue);
  }
  const auto centroid = [](const StickPose& pose) {
    const cv::Moments m = cv::moments(testing::StickMask(pose, cv::Size(kWidth, kHeight), nullptr), true);
    return cv::Point2d(m.m10 / m.m00, m.m01 / m.m00);
  };
  *target_centroid = centroid(target);
  *intruder_centroid = centroid(intruder);
  return frame;
}

struct Followed {
  int frames = 0, on_target = 0, on_intruder = 0, merged = 0;
};

Followed RunCrossing(DetectorOptions options, bool in_front) {
  const cv::Mat scene = Scene();
  options.target_x_px = 60;  // where the target starts
  options.target_y_px = 160;
  SilhouetteDetector detector(options);
  detector.SeedBackground(scene);
  Followed r;
  for (int f = 0; f < kFrames; ++f) {
    cv::Point2d target, intruder;
    const Detection d = detector.Detect(CrossingFrame(scene, f, in_front, &target, &intruder), f);
    ++r.frames;
    r.merged += d.report.status == DetectionStatus::kTargetMerged ? 1 : 0;
    if (d.report.status == DetectionStatus::kNoPerson) continue;
    // On the target: within a fifth of its height of its own centroid (while
    // merged the followed position is the prediction).
    const double to_target = testing::Distance(d.report.centroid_px, target);
    const double to_intruder = testing::Distance(d.report.centroid_px, intruder);
    r.on_target += to_target < 0.2 * 120 ? 1 : 0;
    r.on_intruder += to_intruder < 0.2 * 150 && to_intruder < to_target ? 1 : 0;
  }
  return r;
}

TEST(TargetTracker, StaysOnTheTargetWhenALargerPersonCrossesInFront) {
  const Followed r = RunCrossing(testing::StickFigureOptions(), true);
  EXPECT_GE(r.on_target, 0.98 * r.frames) << "on the intruder in " << r.on_intruder;
  EXPECT_GT(r.merged, 0);  // the crossing did merge the blobs
  EXPECT_EQ(r.on_intruder, 0);
}

TEST(TargetTracker, StaysOnTheTargetWhenALargerPersonCrossesBehind) {
  const Followed r = RunCrossing(testing::StickFigureOptions(), false);
  EXPECT_GE(r.on_target, 0.98 * r.frames) << "on the intruder in " << r.on_intruder;
  EXPECT_EQ(r.on_intruder, 0);
}

TEST(TargetTracker, TheLargestBlobRuleLetsTheIntruderTakeOver) {
  // The rule this replaces: the larger intruder is taken whenever it is apart.
  DetectorOptions options = testing::StickFigureOptions();
  options.follow_target = false;
  const Followed r = RunCrossing(options, true);
  EXPECT_LT(r.on_target, 0.6 * r.frames);
  EXPECT_GT(r.on_intruder, 0.4 * r.frames);
}

TEST(TargetTracker, ReportsWhyABlobIsTheTarget) {
  const cv::Mat scene = Scene();
  DetectorOptions options = testing::StickFigureOptions();
  options.target_x_px = 60;
  options.target_y_px = 160;
  SilhouetteDetector detector(options);
  detector.SeedBackground(scene);
  cv::Point2d target, intruder;
  const Detection first = detector.Detect(CrossingFrame(scene, 0, true, &target, &intruder), 0);
  EXPECT_EQ(first.report.target_reason, "the blob nearest the target point (60, 160)");
  const Detection second = detector.Detect(CrossingFrame(scene, 1, true, &target, &intruder), 1);
  EXPECT_EQ(second.report.target_reason.rfind("cost ", 0), 0u) << second.report.target_reason;
}

// A new person (docs/detector.md: A new person): target numbers.
Blob RectBlob(const cv::Rect& box) {
  Blob b;
  b.box = box;
  b.area_px = box.area();
  b.centroid_px = cv::Point2d(box.x + 0.5 * (box.width - 1), box.y + 0.5 * (box.height - 1));
  b.contour = {box.tl(), {box.x, box.br().y - 1}, {box.br().x - 1, box.br().y - 1}, {box.br().x - 1, box.y}};
  return b;
}

cv::Mat PaintedFrame(const std::vector<std::pair<cv::Rect, cv::Scalar>>& people) {
  cv::Mat bgr(240, 400, CV_8UC3, cv::Scalar(128, 128, 128));
  for (const auto& [box, colour] : people) cv::rectangle(bgr, box, colour, cv::FILLED);
  return bgr;
}

// docs/detector.md: One person, followed. The histogram counts brightness
// too: a black coat and a white one have no saturation, so their hue and
// saturation alone are alike (on a real campus clip a woman in a white coat
// lost the detector to a man in black as they crossed).
TEST(TargetColour, TellsADarkCoatFromALightOneOfTheSameHue) {
  cv::Mat image(100, 200, CV_8UC3);
  cv::RNG rng(5);
  const auto coat = [&](int x0, const cv::Scalar& bgr) {
    cv::Mat roi = image(cv::Rect(x0, 10, 40, 80));
    rng.fill(roi, cv::RNG::NORMAL, bgr, cv::Scalar(3, 3, 3));
    Blob b;
    b.box = cv::Rect(x0, 10, 40, 80);
    b.contour = {{x0, 10}, {x0 + 39, 10}, {x0 + 39, 89}, {x0, 89}};
    b.area_px = 40.0 * 80.0;
    b.centroid_px = cv::Point2d(x0 + 19.5, 49.5);
    return b;
  };
  // One hue and saturation, three times the brightness (hue and saturation
  // alone put them 0.47 apart, inside the gate).
  const Blob dark = coat(10, cv::Scalar(60, 66, 72)), light = coat(80, cv::Scalar(180, 198, 216));
  const Blob dark_again = coat(150, cv::Scalar(60, 66, 72));
  const cv::Mat hd = BlobColourHistogram(image, dark), hl = BlobColourHistogram(image, light);
  const cv::Mat hd2 = BlobColourHistogram(image, dark_again);
  EXPECT_NEAR(cv::sum(hd)[0], 1.0, 1e-6);
  const double apart = cv::compareHist(hd, hl, cv::HISTCMP_BHATTACHARYYA);
  const double same = cv::compareHist(hd, hd2, cv::HISTCMP_BHATTACHARYYA);
  EXPECT_GT(apart, TargetOptions{}.target_max_colour_distance) << "the gate lets the other coat in";
  EXPECT_LT(same, 0.2);
}

TEST(TargetNumbers, ANewPersonGetsANewNumberAndTheSamePersonFoundAgainKeepsIt) {
  TargetOptions o;
  o.target_max_missed_frames = 3;
  TargetTracker tracker(o);
  const cv::Scalar blue(200, 70, 30), red(30, 40, 210);
  const cv::Rect first(50, 60, 30, 100);
  // Frame 0: the first person, number 0, new.
  TargetChoice c = tracker.Choose(PaintedFrame({{first, blue}}), {RectBlob(first)});
  EXPECT_EQ(c.target_id, 0);
  EXPECT_TRUE(c.new_target);
  // Followed: the same number, not new.
  const cv::Rect moved = first + cv::Point(3, 0);
  c = tracker.Choose(PaintedFrame({{moved, blue}}), {RectBlob(moved)});
  EXPECT_EQ(c.target_id, 0);
  EXPECT_FALSE(c.new_target);
  // Gone for longer than target_max_missed_frames: lost, no number.
  for (int f = 0; f < 4; ++f) c = tracker.Choose(PaintedFrame({}), {});
  EXPECT_EQ(c.target_id, -1);
  EXPECT_FALSE(tracker.Active());
  // The same person comes back elsewhere: found again by colour, still 0.
  const cv::Rect back(250, 60, 30, 100);
  c = tracker.Choose(PaintedFrame({{back, blue}}), {RectBlob(back)});
  EXPECT_EQ(c.target_id, 0) << c.reason;
  EXPECT_FALSE(c.new_target);
  EXPECT_EQ(c.reason.rfind("found again by its colour", 0), 0u) << c.reason;
  // Lost again; someone in other clothes comes in: number 1, new.
  for (int f = 0; f < 4; ++f) c = tracker.Choose(PaintedFrame({}), {});
  c = tracker.Choose(PaintedFrame({{back, red}}), {RectBlob(back)});
  EXPECT_EQ(c.target_id, 1) << c.reason;
  EXPECT_TRUE(c.new_target);
  // Reset forgets: numbers start again at 0.
  tracker.Reset();
  c = tracker.Choose(PaintedFrame({{first, blue}}), {RectBlob(first)});
  EXPECT_EQ(c.target_id, 0);
  EXPECT_TRUE(c.new_target);
}

TEST(TargetNumbers, TheDetectorReportsTheNumberWhileMergedAndWhileFollowing) {
  const cv::Mat scene = Scene();
  DetectorOptions options = testing::StickFigureOptions();
  options.target_x_px = 60;
  options.target_y_px = 160;
  SilhouetteDetector detector(options);
  detector.SeedBackground(scene);
  int merged = 0;
  for (int f = 0; f < kFrames; ++f) {
    cv::Point2d target, intruder;
    const Detection d = detector.Detect(CrossingFrame(scene, f, true, &target, &intruder), f);
    // One person is followed through the crossing: always number 0.
    ASSERT_EQ(d.report.target_id, 0) << "frame " << f << ": " << d.report.target_reason;
    merged += d.report.status == DetectionStatus::kTargetMerged ? 1 : 0;
  }
  EXPECT_GT(merged, 0);
  DetectorOptions largest = options;
  largest.follow_target = false;
  SilhouetteDetector plain(largest);
  plain.SeedBackground(scene);
  cv::Point2d target, intruder;
  EXPECT_EQ(plain.Detect(CrossingFrame(scene, 0, true, &target, &intruder), 0).report.target_id, -1);
}

TEST(TargetOptions, BadFieldsAreNamed) {
  TargetOptions o;
  std::string error;
  EXPECT_TRUE(o.Check(&error));
  o.target_gate_heights = 0.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("target_gate_heights"), std::string::npos) << error;
  o = {};
  o.target_max_area_ratio = 1.0;
  EXPECT_FALSE(o.Check(nullptr));
  o = {};
  o.target_max_colour_distance = 1.5;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("target_max_colour_distance"), std::string::npos) << error;
  EXPECT_THROW(TargetTracker{o}, OptionsError);
}

}  // namespace
}  // namespace hgpt::vision
