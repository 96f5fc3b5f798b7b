#include "vision/silhouette_detector.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "core/common/error.h"
#include "core/mocap/extremities.h"
#include "tests/vision/synthetic_figure.h"

namespace hgpt::vision {
namespace {

using testing::Distance;
using testing::StickMask;
using testing::StickPose;
using testing::StickTips;

const cv::Size kSize(640, 480);

cv::Point2d Point(const FrameObservation& o, int j) { return {o.points_px[j].x(), o.points_px[j].y()}; }

std::array<cv::Point2d, kNumTrackedPoints> Drawn(const StickTips& t) {
  return {t.head, t.left_hand, t.right_hand, t.left_foot, t.right_foot, t.hip};
}

// Bounds, for a figure 360 px tall. An extremity: the detector returns the
// contour sample farthest from the centroid under the smoothing window; on a
// round cap of radius r (9 px arm, 12.6 px leg) that sample is off the drawn
// far edge by up to about r when the limb is not pointing away from the
// centroid, plus half the resampling step (~1000 px / 256 / 2 = 2 px) and
// the cleaning (closing) kernel. 0.05 * height = 18 px covers that with
// margin, and is far smaller than the distance between any two extremities.
constexpr double kTipBound = 0.05;
// The pelvis is placed at a fixed fraction of the height from the head top to
// the lowest foot; a stride lifts the lowest point (cos 25 deg) and shifts it
// by about 0.025 * height, so 0.05 * height is the bound.
constexpr double kPelvisBound = 0.05;

void ExpectPose(const StickPose& pose, const std::string& name, bool expect_hands = true) {
  SCOPED_TRACE(name);
  StickTips tips;
  const cv::Mat mask = StickMask(pose, kSize, &tips);
  SilhouetteDetector detector(testing::StickFigureOptions());
  const Detection d = detector.DetectInMask(mask, 7, 123);
  EXPECT_EQ(d.report.status, DetectionStatus::kOk);
  EXPECT_EQ(d.report.num_blobs, 1);
  EXPECT_EQ(d.observation.frame_index, 7u);
  EXPECT_EQ(d.observation.time_ns, 123);
  const auto drawn = Drawn(tips);
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    SCOPED_TRACE(kExtremityNames[j]);
    const bool is_hand = j == kLeftHandIndex || j == kRightHandIndex;
    if (is_hand && !expect_hands) continue;
    ASSERT_TRUE(d.observation.visible[j]);
    const double bound = (j == kPelvisIndex ? kPelvisBound : kTipBound) * pose.height;
    EXPECT_LT(Distance(Point(d.observation, j), drawn[j]), bound)
        << "detected (" << Point(d.observation, j) << ") drawn (" << drawn[j] << ")";
    EXPECT_GT(d.observation.confidence[j], 0.0);
    EXPECT_LE(d.observation.confidence[j], 1.0);
  }
}

TEST(StarSkeleton, ArmsOut) {
  StickPose pose;
  pose.left_arm_deg = -90;
  pose.right_arm_deg = 90;
  pose.height = 300;
  ExpectPose(pose, "arms out");
}

TEST(StarSkeleton, WalkingStride) {
  StickPose pose;
  pose.left_arm_deg = -35;
  pose.right_arm_deg = 35;
  pose.left_leg_deg = -25;
  pose.right_leg_deg = 25;
  ExpectPose(pose, "stride");
}

TEST(StarSkeleton, ArmsDown) {
  StickPose pose;
  pose.left_arm_deg = -25;
  pose.right_arm_deg = 25;
  ExpectPose(pose, "arms down");
}

TEST(StarSkeleton, ArmsRaisedAndAsymmetric) {
  StickPose pose;
  pose.left_arm_deg = -140;
  pose.right_arm_deg = 60;
  pose.left_leg_deg = -15;
  pose.right_leg_deg = 3;
  ExpectPose(pose, "raised");
}

// Arms against the body make no local maximum: the hands are reported not
// visible (or, if found, where they are), never guessed elsewhere.
TEST(StarSkeleton, ArmsAlongTheBodyAreNotGuessed) {
  StickPose pose;
  pose.left_arm_deg = -3;
  pose.right_arm_deg = 3;
  StickTips tips;
  const cv::Mat mask = StickMask(pose, kSize, &tips);
  SilhouetteDetector detector(testing::StickFigureOptions());
  const Detection d = detector.DetectInMask(mask);
  ASSERT_EQ(d.report.status, DetectionStatus::kOk);
  EXPECT_TRUE(d.observation.visible[kHeadIndex]);
  EXPECT_TRUE(d.observation.visible[kLeftFootIndex]);
  EXPECT_TRUE(d.observation.visible[kRightFootIndex]);
  const auto drawn = Drawn(tips);
  for (int j : {kLeftHandIndex, kRightHandIndex}) {
    if (d.observation.visible[j]) {
      EXPECT_LT(Distance(Point(d.observation, j), drawn[j]), kTipBound * pose.height);
    }
  }
}

TEST(Detector, NoPersonInAnEmptyOrTinyMask) {
  SilhouetteDetector detector(testing::StickFigureOptions());
  for (const cv::Size size : {kSize, cv::Size(1, 1), cv::Size(3, 2)}) {
    const Detection d = detector.DetectInMask(cv::Mat::zeros(size, CV_8UC1));
    EXPECT_EQ(d.report.status, DetectionStatus::kNoPerson);
    EXPECT_EQ(d.report.num_blobs, 0);
    EXPECT_EQ(d.observation.NumVisibleExtremities(), 0);
    EXPECT_FALSE(d.observation.visible[kPelvisIndex]);
  }
  // A full tiny mask is one blob smaller than the minimum area.
  EXPECT_EQ(detector.DetectInMask(cv::Mat(5, 5, CV_8UC1, cv::Scalar(255))).report.status,
            DetectionStatus::kNoPerson);
  // Specks below min_blob_area_px are not a person.
  cv::Mat specks = cv::Mat::zeros(kSize, CV_8UC1);
  cv::circle(specks, {100, 100}, 8, cv::Scalar(255), cv::FILLED);
  cv::circle(specks, {400, 300}, 6, cv::Scalar(255), cv::FILLED);
  EXPECT_EQ(detector.DetectInMask(specks).report.status, DetectionStatus::kNoPerson);
}

TEST(Detector, SeveralBlobsPicksTheLargest) {
  StickPose big, small;
  big.hip = {200, 250};
  big.height = 320;
  small.hip = {500, 300};
  small.height = 160;
  cv::Mat mask = cv::Mat::zeros(kSize, CV_8UC1);
  const StickTips big_tips = testing::DrawStickFigure(mask, big, cv::Scalar(255));
  testing::DrawStickFigure(mask, small, cv::Scalar(255));
  SilhouetteDetector detector(testing::StickFigureOptions());
  const Detection d = detector.DetectInMask(mask);
  EXPECT_EQ(d.report.status, DetectionStatus::kSeveralBlobs);
  EXPECT_EQ(d.report.num_blobs, 2);
  EXPECT_TRUE(d.report.blob_box.contains(cv::Point(200, 250)));
  ASSERT_TRUE(d.observation.visible[kHeadIndex]);
  EXPECT_LT(Distance(Point(d.observation, kHeadIndex), big_tips.head), kTipBound * big.height);
  EXPECT_LT(Distance(Point(d.observation, kPelvisIndex), big_tips.hip), kPelvisBound * big.height);
  // The silhouette for overlays holds the chosen blob only.
  EXPECT_EQ(d.report.silhouette.at<uchar>(300, 500), 0);
  EXPECT_EQ(d.report.silhouette.at<uchar>(250, 200), 255);
  EXPECT_EQ(d.report.foreground.at<uchar>(300, 500), 255);
}

TEST(Detector, MaskOfAnyTypeGivesTheSameResult) {
  StickPose pose;
  pose.left_arm_deg = -90;
  pose.right_arm_deg = 70;
  const cv::Mat mask = StickMask(pose, kSize, nullptr);
  SilhouetteDetector reference_detector(testing::StickFigureOptions());
  const FrameObservation reference = reference_detector.DetectInMask(mask).observation;
  cv::Mat as_float, as_bgr, as_bool16;
  mask.convertTo(as_float, CV_32F, 1.0 / 255.0);
  cv::cvtColor(mask, as_bgr, cv::COLOR_GRAY2BGR);
  mask.convertTo(as_bool16, CV_16U, 1.0 / 255.0);
  for (const cv::Mat& m : {as_float, as_bgr, as_bool16}) {
    SilhouetteDetector detector(testing::StickFigureOptions());
    const FrameObservation o = detector.DetectInMask(m).observation;
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      EXPECT_EQ(o.visible[j], reference.visible[j]);
      EXPECT_EQ((o.points_px[j] - reference.points_px[j]).norm(), 0.0);
    }
  }
}

TEST(Detector, BadInputIsAClearError) {
  SilhouetteDetector detector(testing::StickFigureOptions());
  EXPECT_THROW(detector.DetectInMask(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(detector.Detect(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(detector.LearnBackground(cv::Mat()), std::invalid_argument);
  try {
    detector.Detect(cv::Mat(10, 10, CV_8UC2, cv::Scalar(0, 0)));
    ADD_FAILURE() << "2-channel image accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("channels"), std::string::npos) << e.what();
  }
  // Float, grey and BGRA frames are converted, tiny ones give no person.
  DetectorOptions options = testing::StickFigureOptions();
  options.warmup_frames = 1;
  SilhouetteDetector tolerant(options);
  EXPECT_EQ(tolerant.Detect(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5))).report.status,
            DetectionStatus::kWarmingUp);
  EXPECT_EQ(tolerant.Detect(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5))).report.status,
            DetectionStatus::kNoPerson);
  EXPECT_NO_THROW(tolerant.Detect(cv::Mat(4, 4, CV_8UC1, cv::Scalar(7))));
  EXPECT_NO_THROW(tolerant.Detect(cv::Mat(1, 1, CV_8UC4, cv::Scalar(1, 2, 3, 4))));
  // A decode failure is reported, not thrown.
  VideoFrame failed;
  failed.status = FrameStatus::kDecodeFailed;
  failed.frame_index = 9;
  const Detection d = tolerant.Process(failed);
  EXPECT_EQ(d.report.status, DetectionStatus::kDecodeFailure);
  EXPECT_EQ(d.observation.frame_index, 9u);
  EXPECT_EQ(d.observation.NumVisibleExtremities(), 0);
}

TEST(Detector, OptionsAreChecked) {
  std::string error;
  EXPECT_TRUE(DetectorOptions().Check(&error)) << error;
  const auto expect_bad = [](DetectorOptions o, const std::string& field) {
    std::string message;
    EXPECT_FALSE(o.Check(&message)) << field;
    EXPECT_NE(message.find(field), std::string::npos) << message;
    EXPECT_THROW(SilhouetteDetector{o}, OptionsError);
  };
  DetectorOptions o;
  o.history = 0;
  expect_bad(o, "history");
  o = {};
  o.learning_rate = 2.0;
  expect_bad(o, "learning_rate");
  o = {};
  o.smoothing_window = 4;
  expect_bad(o, "smoothing_window");
  o = {};
  o.min_peak_prominence = 0.0;
  expect_bad(o, "min_peak_prominence");
  o = {};
  o.min_blob_area_px = -1;
  expect_bad(o, "min_blob_area_px");
  o = {};
  o.max_jump = 0;
  expect_bad(o, "max_jump");
  o = {};
  o.foreground_threshold = 0;
  expect_bad(o, "foreground_threshold");
  o = {};
  o.pelvis_height_fraction = 1.0;
  expect_bad(o, "pelvis_height_fraction");
}

// A static textured background with camera noise; a figure walks in after
// the warm-up frames.
class BackgroundSubtraction : public ::testing::TestWithParam<BackgroundMethod> {};

TEST_P(BackgroundSubtraction, FindsAMovingFigureAfterWarmUp) {
  cv::Mat background(kSize, CV_8UC3);
  cv::RNG rng(20261213);
  rng.fill(background, cv::RNG::UNIFORM, cv::Scalar::all(60), cv::Scalar::all(200));
  cv::GaussianBlur(background, background, cv::Size(0, 0), 3.0);
  cv::rectangle(background, {50, 300}, {250, 470}, cv::Scalar(40, 120, 200), cv::FILLED);
  cv::line(background, {0, 380}, {639, 380}, cv::Scalar(230, 230, 230), 6);

  DetectorOptions options = testing::StickFigureOptions();
  options.background_method = GetParam();
  options.warmup_frames = 20;
  SilhouetteDetector detector(options);
  const auto noisy = [&](const cv::Mat& clean) {
    cv::Mat noise(clean.size(), CV_16SC3), out;
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(3));
    clean.convertTo(out, CV_16SC3);
    out += noise;
    out.convertTo(out, CV_8UC3);
    return out;
  };
  uint64_t index = 0;
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(detector.Detect(noisy(background), index++).report.status, DetectionStatus::kWarmingUp);
  }
  EXPECT_TRUE(detector.IsWarmedUp());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(detector.Detect(noisy(background), index++).report.status, DetectionStatus::kNoPerson);
  }
  int found = 0;
  for (int i = 0; i < 12; ++i) {
    StickPose pose;
    pose.hip = {150.0 + 30.0 * i, 240};
    pose.height = 340;
    pose.left_arm_deg = -40 + 3 * i;
    pose.right_arm_deg = 40 - 3 * i;
    pose.left_leg_deg = -20 + 3 * i;
    pose.right_leg_deg = 20 - 3 * i;
    cv::Mat frame = background.clone();
    const StickTips tips = testing::DrawStickFigure(frame, pose, cv::Scalar(30, 30, 90));
    const Detection d = detector.Detect(noisy(frame), index++);
    SCOPED_TRACE("frame " + std::to_string(i));
    ASSERT_NE(d.report.status, DetectionStatus::kNoPerson);
    EXPECT_EQ(d.report.num_blobs, 1);
    EXPECT_TRUE(d.report.blob_box.contains(cv::Point(cvRound(pose.hip.x), cvRound(pose.hip.y))));
    if (d.observation.visible[kHeadIndex] &&
        Distance(Point(d.observation, kHeadIndex), tips.head) < kTipBound * pose.height &&
        Distance(Point(d.observation, kPelvisIndex), tips.hip) < kPelvisBound * pose.height) {
      ++found;
    }
  }
  // Every frame has the head and pelvis where drawn.
  EXPECT_EQ(found, 12);
}

INSTANTIATE_TEST_SUITE_P(Methods, BackgroundSubtraction,
                         ::testing::Values(BackgroundMethod::kMog2, BackgroundMethod::kKnn));

}  // namespace
}  // namespace hgpt::vision

namespace hgpt::vision {
namespace {

// Cost of keeping the labels of a pair from frame a to frame b, and of swapping them.
double PairCost(const FrameObservation& a, const FrameObservation& b, int l, int r, bool swapped) {
  const int bl = swapped ? r : l, br = swapped ? l : r;
  return (a.points_px[l] - b.points_px[bl]).norm() + (a.points_px[r] - b.points_px[br]).norm();
}

// A walk cycle seen from the side: the legs swing through each other (their
// feet merge into one tip while they pass), the arms swing in opposition and
// the body moves right, 1.5 degrees and 4 px per frame.
TEST(LabelStability, NoLeftRightFlipBetweenFrames) {
  SilhouetteDetector detector(testing::StickFigureOptions());
  std::optional<FrameObservation> previous;
  int pairs_checked = 0, merged_frames = 0;
  for (int f = 0; f < 40; ++f) {
    const double swing = -30.0 + 1.5 * f;  // -30 .. +28.5 degrees
    StickPose pose;
    pose.hip = {160.0 + 4.0 * f, 250};
    pose.left_leg_deg = swing;
    pose.right_leg_deg = -swing;
    pose.left_arm_deg = -45 - 0.5 * swing;
    pose.right_arm_deg = 45 - 0.5 * swing;
    StickTips tips;
    const cv::Mat mask = StickMask(pose, kSize, &tips);
    const Detection d = detector.DetectInMask(mask, static_cast<uint64_t>(f));
    ASSERT_EQ(d.report.status, DetectionStatus::kOk);
    const FrameObservation& o = d.observation;
    SCOPED_TRACE("frame " + std::to_string(f));
    // Whatever is reported lies on a drawn tip: nothing is guessed.
    const auto drawn = Drawn(tips);
    for (int j = 0; j < kNumExtremities; ++j) {
      if (!o.visible[j]) continue;
      double nearest = 1e9;
      for (int k = 0; k < kNumExtremities; ++k) nearest = std::min(nearest, Distance(Point(o, j), drawn[k]));
      EXPECT_LT(nearest, kTipBound * pose.height) << kExtremityNames[j];
    }
    if (!(o.visible[kLeftFootIndex] && o.visible[kRightFootIndex])) ++merged_frames;
    if (previous) {
      for (const auto& [l, r] : {std::pair{kLeftHandIndex, kRightHandIndex}, std::pair{kLeftFootIndex, kRightFootIndex}}) {
        if (!(o.visible[l] && o.visible[r] && previous->visible[l] && previous->visible[r])) continue;
        ++pairs_checked;
        EXPECT_LE(PairCost(*previous, o, l, r, false), PairCost(*previous, o, l, r, true))
            << kExtremityNames[l] << " and " << kExtremityNames[r] << " swapped";
      }
    }
    previous = o;
  }
  // The feet do merge while the legs pass, and most frames are checked.
  EXPECT_GT(merged_frames, 0);
  EXPECT_LT(merged_frames, 15);
  EXPECT_GT(pairs_checked, 50);
}


// A side view reaching forward: both hands on the image left, one sweeping
// from above the head down past the other, 0.25 height apart vertically when
// their image x order swaps. Labelling by image x alone would swap the hands
// there; matching to the previous frame keeps each label on its hand.
TEST(LabelStability, HandsKeepTheirLabelsWhenTheirXOrderSwaps) {
  SilhouetteDetector detector(testing::StickFigureOptions());
  std::optional<FrameObservation> previous;
  int both_visible = 0;
  bool x_order_swapped = false;
  for (int f = 0; f <= 30; ++f) {
    StickPose pose;
    pose.shoulder_half_width = 0.0;
    pose.left_arm_deg = -130.0 + 35.0 * f / 30.0;  // sweeping down, starts above the head
    pose.right_arm_deg = -75.0 + 10.0 * f / 30.0;  // reaching forward, nearly still
    pose.left_leg_deg = -10;
    pose.right_leg_deg = 12;
    StickTips tips;
    const cv::Mat mask = StickMask(pose, kSize, &tips);
    const FrameObservation o = detector.DetectInMask(mask, static_cast<uint64_t>(f)).observation;
    SCOPED_TRACE("frame " + std::to_string(f));
    if (tips.left_hand.x < tips.right_hand.x) x_order_swapped = true;
    if (!(o.visible[kLeftHandIndex] && o.visible[kRightHandIndex])) continue;
    ++both_visible;
    // Each label stays on the same drawn hand; which one it started on is
    // the geometric rule's choice (image x) in the first frame.
    const bool left_on_sweeping = Distance(Point(o, kLeftHandIndex), tips.left_hand) < kTipBound * pose.height;
    const bool left_on_still = Distance(Point(o, kLeftHandIndex), tips.right_hand) < kTipBound * pose.height;
    EXPECT_TRUE(left_on_sweeping || left_on_still);
    if (previous && previous->visible[kLeftHandIndex] && previous->visible[kRightHandIndex]) {
      EXPECT_LE(PairCost(*previous, o, kLeftHandIndex, kRightHandIndex, false),
                PairCost(*previous, o, kLeftHandIndex, kRightHandIndex, true));
    }
    if (f == 0) {
      // Frame 0: the still hand is the image-left one, so it gets left_hand.
      EXPECT_TRUE(left_on_still);
    } else {
      EXPECT_TRUE(left_on_still) << "left_hand moved to the other hand";
    }
    previous = o;
  }
  EXPECT_TRUE(x_order_swapped) << "the sequence must swap the hands' image x order";
  EXPECT_GE(both_visible, 28);
}


// What the renderer will give: a shaded figure (limbs of several colours,
// anti-aliased edges) over a known background. The mask is "differs from the
// background"; DetectInMask finds the drawn ends.
TEST(Detector, DetectInMaskOnARenderedFrameWithAKnownBackground) {
  cv::Mat background(kSize, CV_8UC3, cv::Scalar(90, 95, 100));
  cv::Mat frame = background.clone();
  StickPose pose;
  pose.left_arm_deg = -70;
  pose.right_arm_deg = 40;
  pose.left_leg_deg = -18;
  pose.right_leg_deg = 10;
  cv::Mat layer = cv::Mat::zeros(kSize, CV_8UC1);
  const StickTips tips = testing::DrawStickFigure(layer, pose, cv::Scalar(255));
  // Shade: brightness varies with the row, like a lit body.
  for (int y = 0; y < frame.rows; ++y) {
    for (int x = 0; x < frame.cols; ++x) {
      if (layer.at<uchar>(y, x) == 0) continue;
      const double shade = 0.5 + 0.5 * std::cos(y / 40.0);
      frame.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(60 + 150 * shade), 140,
                                            cv::saturate_cast<uchar>(200 - 100 * shade));
    }
  }
  cv::Mat difference, mask;
  cv::absdiff(frame, background, difference);
  cv::cvtColor(difference, mask, cv::COLOR_BGR2GRAY);
  SilhouetteDetector detector(testing::StickFigureOptions());
  const Detection d = detector.DetectInMask(mask);
  ASSERT_EQ(d.report.status, DetectionStatus::kOk);
  const auto drawn = Drawn(tips);
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    SCOPED_TRACE(kExtremityNames[j]);
    ASSERT_TRUE(d.observation.visible[j]);
    const double bound = (j == kPelvisIndex ? kPelvisBound : kTipBound) * pose.height;
    EXPECT_LT(Distance(Point(d.observation, j), drawn[j]), bound);
  }
}

}  // namespace
}  // namespace hgpt::vision
