// The silhouette detector's bounded working size (docs/detector.md: Working
// size): the scale and its mappings, the pixel options converted from frame
// pixels, the same scene at 960x540 and 1920x1080 giving the same points
// (twice as far out), and a frame at or below the working height detected
// exactly as before (bit for bit against the parts run by hand).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <string>
#include <vector>

#include "core/common/error.h"
#include "tests/vision/synthetic_figure.h"
#include "vision/detector_fields.h"
#include "vision/labelling.h"
#include "vision/silhouette_detector.h"
#include "vision/star_skeleton.h"

namespace hgpt::vision {
namespace {

using testing::DrawStickFigure;
using testing::StickPose;
using testing::StickTips;

cv::Point2d Point(const FrameObservation& o, int j) { return {o.points_px[j].x(), o.points_px[j].y()}; }

// A point of the 960x540 scene in the 1920x1080 one: pixel centres
// (docs/design.md 6), so x -> 2 x + 0.5.
cv::Point2d Doubled(const cv::Point2d& p) { return {2.0 * p.x + 0.5, 2.0 * p.y + 0.5}; }

// The pose of the 960x540 scene drawn at twice the size.
StickPose DoubledPose(StickPose pose) {
  pose.hip = Doubled(pose.hip);
  pose.height *= 2.0;
  return pose;
}

// A walking pose of frame f in the 960x540 scene: 300 px tall.
StickPose WalkPose(int f) {
  StickPose pose;
  pose.height = 300;
  pose.hip = {300.0 + 12.0 * f, 120.0 + 0.47 * 300};
  const double swing = 30.0 * std::sin(0.5 * f);
  pose.left_leg_deg = -swing;
  pose.right_leg_deg = swing;
  pose.left_arm_deg = -40 + swing;
  pose.right_arm_deg = 40 + swing;
  return pose;
}

DetectorOptions Options(int working_height_px) {
  DetectorOptions o = testing::StickFigureOptions();
  o.working_height_px = working_height_px;
  return o;
}

// The same options for the scene at 960x540 (pixel_scale 1) and at
// 1920x1080 (2), in each one's frame pixels: the cleaning kernels and the
// minimum area of the 1080p frame are the 540p ones twice as long.
DetectorOptions SceneOptions(int pixel_scale, int working_height_px) {
  DetectorOptions o = Options(working_height_px);
  o.open_kernel_px = pixel_scale == 1 ? 1 : 2;
  o.close_kernel_px = pixel_scale == 1 ? 5 : 10;
  o.min_blob_area_px = pixel_scale == 1 ? 100 : 400;
  // The extremities' Kalman gate (docs/detector.md) is a threshold on a
  // continuous distance: at frame 5 of this stick walk a tip's one-sample
  // shift between the two sizes crosses it, and one size keeps the point
  // while the other drops it. These tests are about the mapping between
  // sizes, so the gate is opened; ExtremityFilter.* tests the gate itself.
  o.kalman_gate_chi2 = 1e9;
  return o;
}

TEST(WorkingSize, SizesScalesAndTheirMappings) {
  EXPECT_EQ(WorkingSize({1920, 1080}, 480), cv::Size(853, 480));
  EXPECT_EQ(WorkingSize({1920, 1080}, 540), cv::Size(960, 540));
  EXPECT_EQ(WorkingSize({640, 480}, 480), cv::Size(640, 480));  // at the working height: not scaled
  EXPECT_EQ(WorkingSize({640, 360}, 480), cv::Size(640, 360));
  EXPECT_EQ(WorkingSize({1920, 1080}, 0), cv::Size(1920, 1080));
  EXPECT_EQ(WorkingSize({4000, 10}, 5), cv::Size(2000, 5));
  EXPECT_THROW(WorkingSize({640, 480}, -1), std::invalid_argument);

  EXPECT_TRUE(ScaleOf({640, 480}, {640, 480}).IsIdentity());
  const WorkingScale s = ScaleOf({1920, 1080}, {853, 480});
  EXPECT_DOUBLE_EQ(s.x, 1920.0 / 853.0);
  EXPECT_DOUBLE_EQ(s.y, 2.25);
  // Round trip, and the closed form of the pixel-centre convention: the
  // working pixel 0 covers frame pixels [0, 2.25), centre 1.125 - 0.5.
  const cv::Point2d p(123.25, 400.5);
  EXPECT_NEAR(cv::norm(s.ToFrame(s.ToWorking(p)) - p), 0.0, 1e-9);
  EXPECT_NEAR(s.ToFrame(cv::Point2d(0, 0)).y, 0.625, 1e-12);
  EXPECT_NEAR(s.ToFrame(cv::Point2d(479, 479)).y, 1080 - 0.5 - 1.125, 1e-9);
  EXPECT_DOUBLE_EQ(s.AreaToFrame(100.0), 100.0 * s.x * s.y);
  // A box covers the frame pixels its working pixels cover, clipped.
  const WorkingScale two{2.0, 2.0};
  EXPECT_EQ(two.ToFrame(cv::Rect(10, 20, 5, 7), {1920, 1080}), cv::Rect(20, 40, 10, 14));
  EXPECT_EQ(two.ToFrame(cv::Rect(955, 535, 5, 5), {1919, 1079}), cv::Rect(1910, 1070, 9, 9));
  EXPECT_EQ(s.ToFrame(cv::Rect(0, 0, 853, 480), {1920, 1080}), cv::Rect(0, 0, 1920, 1080));
}

// ScaleDown: at a whole factor exactly cv::resize INTER_AREA (the mean of
// each block); at a fractional one a linear ramp stays the ramp sampled at
// the mapped pixel centres (WorkingScale::ToFrame), so the two steps keep the
// geometry the outputs are mapped back with.
TEST(WorkingSize, ScaleDownAveragesAndKeepsTheGeometry) {
  cv::Mat image(1080, 1920, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(image, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(256));
  cv::Mat area;
  cv::resize(image, area, {960, 540}, 0, 0, cv::INTER_AREA);
  EXPECT_EQ(cv::norm(ScaleDown(image, {960, 540}), area, cv::NORM_INF), 0.0);
  EXPECT_EQ(ScaleDown(image, image.size()).data, image.data);
  EXPECT_THROW(ScaleDown(image, {1921, 10}), std::invalid_argument);
  // A ramp of 0.1 levels per frame pixel across, 0.2 down (float, no rounding).
  cv::Mat ramp(1080, 1920, CV_32FC1);
  for (int y = 0; y < ramp.rows; ++y)
    for (int x = 0; x < ramp.cols; ++x) ramp.at<float>(y, x) = static_cast<float>(0.1 * x + 0.2 * y);
  for (const cv::Size working : {cv::Size(853, 480), cv::Size(1280, 720), cv::Size(480, 270)}) {
    SCOPED_TRACE(working.height);
    const cv::Mat small = ScaleDown(ramp, working);
    ASSERT_EQ(small.size(), working);
    const WorkingScale s = ScaleOf(ramp.size(), working);
    double worst = 0.0;
    for (int y = 2; y < working.height - 2; y += 7) {
      for (int x = 2; x < working.width - 2; x += 7) {
        const cv::Point2d f = s.ToFrame(cv::Point2d(x, y));
        worst = std::max(worst, std::abs(small.at<float>(y, x) - (0.1 * f.x + 0.2 * f.y)));
      }
    }
    EXPECT_LT(worst, 1e-2);  // float rounding of values up to 400
  }
}

TEST(WorkingSize, PixelOptionsAreConvertedFromFramePixels) {
  SegmentationOptions o;
  o.min_blob_area_px = 400;
  o.open_kernel_px = 3;
  o.close_kernel_px = 9;
  const SegmentationOptions same = InWorkingPixels(o, WorkingScale{});
  EXPECT_EQ(same.min_blob_area_px, 400);
  EXPECT_EQ(same.open_kernel_px, 3);
  EXPECT_EQ(same.close_kernel_px, 9);
  const SegmentationOptions half = InWorkingPixels(o, WorkingScale{2.0, 2.0});
  EXPECT_DOUBLE_EQ(half.min_blob_area_px, 100.0);
  EXPECT_EQ(half.open_kernel_px, 1);   // 1.5 -> the nearest odd size
  EXPECT_EQ(half.close_kernel_px, 5);  // 4.5 -> 5
  const SegmentationOptions p1080 = InWorkingPixels(o, WorkingScale{1920.0 / 853.0, 2.25});
  EXPECT_NEAR(p1080.min_blob_area_px, 400.0 / (2.25 * 1920.0 / 853.0), 1e-9);
  EXPECT_EQ(p1080.close_kernel_px, 5);  // 4 -> 5: odd keeps the element centred
  o.open_kernel_px = 0;
  o.close_kernel_px = 31;
  const SegmentationOptions quarter = InWorkingPixels(o, WorkingScale{4.0, 4.0});
  EXPECT_EQ(quarter.open_kernel_px, 0);  // off stays off
  EXPECT_EQ(quarter.close_kernel_px, 7);
  // Everything else is unchanged.
  EXPECT_EQ(quarter.foreground_threshold, o.foreground_threshold);
  EXPECT_EQ(quarter.several_blobs_min_fraction, o.several_blobs_min_fraction);
}

TEST(WorkingSize, BadValuesAreRejectedWithTheField) {
  for (int bad : {-1, 1, 119}) {
    DetectorOptions o;
    o.working_height_px = bad;
    std::string message;
    EXPECT_FALSE(o.Check(&message)) << bad;
    EXPECT_FALSE(o.Check(nullptr));
    EXPECT_NE(message.find("working_height_px"), std::string::npos) << message;
    EXPECT_NE(message.find("got " + std::to_string(bad)), std::string::npos) << message;
    EXPECT_THROW(SilhouetteDetector{o}, OptionsError);
  }
  for (int good : {0, 120, 480, 4320}) {
    DetectorOptions o;
    o.working_height_px = good;
    std::string message;
    EXPECT_TRUE(o.Check(&message)) << good << ": " << message;
  }
  EXPECT_EQ(DetectorOptions().working_height_px, 480);
  // One row of the field table: the settings key and the flag.
  bool found = false;
  for (const auto& f : DetectorFields().fields) {
    if (f.key != "working_height_px") continue;
    found = true;
    EXPECT_EQ(f.flag, "detector-working-height-px");
  }
  EXPECT_TRUE(found);
}

// Every output of two detections, bit for bit.
void ExpectIdentical(const Detection& a, const Detection& b) {
  EXPECT_EQ(a.report.status, b.report.status);
  EXPECT_EQ(a.report.num_blobs, b.report.num_blobs);
  EXPECT_EQ(a.report.blob_area_px, b.report.blob_area_px);
  EXPECT_EQ(a.report.blob_box, b.report.blob_box);
  EXPECT_EQ(a.report.centroid_px, b.report.centroid_px);
  EXPECT_EQ(a.report.contour, b.report.contour);
  EXPECT_EQ(a.report.target_reason, b.report.target_reason);
  EXPECT_EQ(a.report.mask_scale, cv::Point2d(1, 1));
  ASSERT_EQ(a.report.peaks.size(), b.report.peaks.size());
  for (size_t i = 0; i < a.report.peaks.size(); ++i) {
    EXPECT_EQ(a.report.peaks[i].point_px, b.report.peaks[i].point_px);
    EXPECT_EQ(a.report.peaks[i].distance_px, b.report.peaks[i].distance_px);
    EXPECT_EQ(a.report.peaks[i].prominence_px, b.report.peaks[i].prominence_px);
    EXPECT_EQ(a.report.peaks[i].sample, b.report.peaks[i].sample);
  }
  for (const auto& [x, y] : {std::pair{&a.report.foreground, &b.report.foreground},
                             std::pair{&a.report.silhouette, &b.report.silhouette}}) {
    ASSERT_EQ(x->size(), y->size());
    if (!x->empty()) {
      EXPECT_EQ(cv::norm(*x, *y, cv::NORM_INF), 0.0);
    }
  }
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    EXPECT_EQ(a.observation.visible[j], b.observation.visible[j]) << j;
    EXPECT_EQ(a.observation.points_px[j], b.observation.points_px[j]) << j;
    EXPECT_EQ(a.observation.confidence[j], b.observation.confidence[j]) << j;
  }
}

// At or below the working height nothing is scaled: the detector gives what
// the parts give when run by hand (segmentation.h, star_skeleton.h,
// labelling.h: the code before the working size), bit for bit, and the same
// with every working height at or above the frame's, or 0.
TEST(WorkingSize, AFrameAtOrBelowTheWorkingHeightIsDetectedAsBefore) {
  const cv::Size size(640, 480);
  std::vector<SilhouetteDetector> detectors;
  for (int h : {480, 0, 1080}) detectors.emplace_back(Options(h));
  const DetectorOptions by_hand = Options(480);
  ExtremityLabeller labeller(by_hand);
  for (int f = 0; f < 12; ++f) {
    StickPose pose = WalkPose(f);
    pose.hip.y += 20;
    const cv::Mat mask = testing::StickMask(pose, size, nullptr);
    SCOPED_TRACE("frame " + std::to_string(f));
    Detection reference;
    reference.report = SegmentForeground(mask, by_hand);
    ASSERT_EQ(reference.report.status, DetectionStatus::kOk);
    reference.report.peaks = StarSkeletonPeaks(reference.report.contour, reference.report.centroid_px,
                                               reference.report.blob_box.height, by_hand);
    labeller.Label(reference.report, &reference.observation);
    std::vector<Detection> found;
    for (SilhouetteDetector& d : detectors) found.push_back(d.DetectInMask(mask, static_cast<uint64_t>(f)));
    // The parts have no target tracker; on one blob it picks that blob.
    EXPECT_FALSE(found[0].report.target_reason.empty());
    reference.report.target_reason = found[0].report.target_reason;
    ExpectIdentical(found[0], reference);
    ExpectIdentical(found[1], found[0]);
    ExpectIdentical(found[2], found[0]);
  }
  // One row less and the frame is scaled: the check above can tell.
  SilhouetteDetector scaled(Options(479));
  const Detection d = scaled.DetectInMask(testing::StickMask(WalkPose(0), size, nullptr));
  EXPECT_NE(d.report.mask_scale, cv::Point2d(1, 1));
  EXPECT_EQ(d.report.silhouette.rows, 479);
}

// The 1080p mask scaled down as the detector does it is the 540p mask: then
// every output of the 1080p detection at working height 540 is the 540p
// detection mapped by the closed form of the pixel-centre convention
// (x -> 2 x + 0.5, areas x 4, boxes x 2), to rounding.
TEST(WorkingSize, TheScaledDownMaskGivesTheSameDetectionMapped) {
  SilhouetteDetector small(SceneOptions(1, 540)), large(SceneOptions(2, 540));
  for (int f = 0; f < 6; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const cv::Mat mask_1080 = testing::StickMask(DoubledPose(WalkPose(2 * f)), {1920, 1080}, nullptr);
    cv::Mat mask_540;
    cv::resize(mask_1080, mask_540, {960, 540}, 0, 0, cv::INTER_AREA);
    cv::threshold(mask_540, mask_540, 127, 255, cv::THRESH_BINARY);
    const Detection a = small.DetectInMask(mask_540);
    const Detection b = large.DetectInMask(mask_1080);
    ASSERT_EQ(a.report.status, DetectionStatus::kOk);
    EXPECT_EQ(b.report.status, a.report.status);
    EXPECT_EQ(b.report.mask_scale, cv::Point2d(2, 2));
    EXPECT_EQ(cv::norm(b.report.silhouette, a.report.silhouette, cv::NORM_INF), 0.0);
    EXPECT_EQ(b.report.blob_area_px, 4.0 * a.report.blob_area_px);
    const cv::Rect box = a.report.blob_box;
    EXPECT_EQ(b.report.blob_box, cv::Rect(2 * box.x, 2 * box.y, 2 * box.width, 2 * box.height));
    EXPECT_LT(cv::norm(b.report.centroid_px - Doubled(a.report.centroid_px)), 1e-9);
    ASSERT_EQ(b.report.contour.size(), a.report.contour.size());
    for (size_t i = 0; i < a.report.contour.size(); ++i)  // 2 x + 0.5, rounded half up
      ASSERT_EQ(b.report.contour[i], 2 * a.report.contour[i] + cv::Point(1, 1)) << i;
    ASSERT_EQ(b.report.peaks.size(), a.report.peaks.size());
    for (size_t i = 0; i < a.report.peaks.size(); ++i) {
      EXPECT_LT(cv::norm(b.report.peaks[i].point_px - Doubled(a.report.peaks[i].point_px)), 1e-9);
      EXPECT_NEAR(b.report.peaks[i].distance_px, 2.0 * a.report.peaks[i].distance_px, 1e-9);
      EXPECT_NEAR(b.report.peaks[i].prominence_px, 2.0 * a.report.peaks[i].prominence_px, 1e-9);
    }
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      ASSERT_EQ(b.observation.visible[j], a.observation.visible[j]) << j;
      EXPECT_EQ(b.observation.confidence[j], a.observation.confidence[j]) << j;
      if (!a.observation.visible[j]) {
        EXPECT_EQ(b.observation.points_px[j], Vec2::Zero());
        continue;
      }
      EXPECT_LT(cv::norm(Point(b.observation, j) - Doubled(Point(a.observation, j))), 1e-9) << j;
    }
  }
}

// Bounds between a 1920x1080 detection at working height 540 and twice the
// 960x540 one, the two scenes drawn apart: OpenCV's rounding of radii and
// line widths makes the 540p figure up to a pixel fatter (4.7 % more area),
// so the contour's 256 star-skeleton samples, 11.3 px apart at 1080p, fall
// elsewhere along it and a tip moves by up to a sample. Measured over the 8
// frames of each test: points 12.2 px (mask) and 8.8 px (video), centroid
// 2.7 px, area 4.7 %, contour 3.2 px from the full-size one.
constexpr double kTwiceBoundPx = 16.0;
constexpr double kTwiceCentroidBoundPx = 4.0;
constexpr double kTwiceAreaBound = 0.06;  // relative

// The same scene drawn as masks at 960x540 and at 1920x1080 (twice the
// size): with working height 540 the 1080p detections are the 540p ones
// twice as far out, and near what a detector at full size finds.
TEST(WorkingSize, TheSameMaskAtTwiceTheSizeGivesTwiceThePoints) {
  SilhouetteDetector small(SceneOptions(1, 540)), large(SceneOptions(2, 540)), full(SceneOptions(2, 0));
  for (int f = 0; f < 8; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const StickPose pose = WalkPose(f);
    const cv::Mat mask_540 = testing::StickMask(pose, {960, 540}, nullptr);
    const cv::Mat mask_1080 = testing::StickMask(DoubledPose(pose), {1920, 1080}, nullptr);
    const Detection a = small.DetectInMask(mask_540);
    const Detection b = large.DetectInMask(mask_1080);
    const Detection c = full.DetectInMask(mask_1080);
    ASSERT_EQ(a.report.status, DetectionStatus::kOk);
    ASSERT_EQ(b.report.status, DetectionStatus::kOk);
    EXPECT_EQ(a.report.mask_scale, cv::Point2d(1, 1));
    EXPECT_EQ(b.report.mask_scale, cv::Point2d(2, 2));
    EXPECT_EQ(b.report.silhouette.size(), cv::Size(960, 540));
    EXPECT_LT(cv::norm(b.report.centroid_px - Doubled(a.report.centroid_px)), kTwiceCentroidBoundPx);
    EXPECT_NEAR(b.report.blob_area_px, 4.0 * a.report.blob_area_px, kTwiceAreaBound * b.report.blob_area_px);
    EXPECT_NEAR(b.report.blob_area_px, c.report.blob_area_px, kTwiceAreaBound * c.report.blob_area_px);
    EXPECT_NEAR(b.report.blob_box.height, c.report.blob_box.height, 3);
    EXPECT_NEAR(b.report.blob_box.y, c.report.blob_box.y, 3);
    // The contour is in frame pixels: every point near the rim found at full size.
    ASSERT_FALSE(b.report.contour.empty());
    for (const cv::Point& p : b.report.contour)
      ASSERT_LT(std::abs(cv::pointPolygonTest(c.report.contour, cv::Point2f(p), true)), 4.5) << p;
    for (const StarPeak& p : b.report.peaks)
      EXPECT_NEAR(p.distance_px, cv::norm(p.point_px - b.report.centroid_px), 1e-9);
    int visible = 0;
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      SCOPED_TRACE(j);
      ASSERT_EQ(b.observation.visible[j], a.observation.visible[j]);
      if (!b.observation.visible[j]) {
        EXPECT_EQ(b.observation.points_px[j], Vec2::Zero());
        continue;
      }
      ++visible;
      EXPECT_LT(cv::norm(Point(b.observation, j) - Doubled(Point(a.observation, j))), kTwiceBoundPx);
      if (c.observation.visible[j]) {
        EXPECT_LT(cv::norm(Point(b.observation, j) - Point(c.observation, j)), kTwiceBoundPx);
      }
      EXPECT_NEAR(b.observation.confidence[j], a.observation.confidence[j], 0.05);
    }
    EXPECT_GE(visible, 4);
  }
}

// A textured background with camera noise (seeded), the 1080p one the 540p
// one upscaled, each frame with its own noise; the detectors are seeded with
// the clean plate at their frame's size.
// Frame f's camera noise (uniform in +-5 levels, sd 3.2): a window of one
// noise image, moved by f pixels (a fresh draw per frame costs 6 M draws at 1080p).
class Noise {
 public:
  Noise(cv::Size size, cv::RNG& rng) : image_(size + cv::Size(64, 64), CV_8UC3) {
    rng.fill(image_, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(11));
    size_ = size;
  }
  cv::Mat Add(const cv::Mat& clean, int f) const {
    return clean + image_(cv::Rect(cv::Point(5 * f % 64, 3 * f % 64), size_)) - cv::Scalar::all(5);
  }

 private:
  cv::Mat image_;
  cv::Size size_;
};

TEST(WorkingSize, TheSameVideoAtTwiceTheSizeGivesTwiceThePoints) {
  cv::Mat plate_540(540, 960, CV_8UC3), plate_1080;
  cv::RNG rng(20261221);
  rng.fill(plate_540, cv::RNG::UNIFORM, cv::Scalar::all(60), cv::Scalar::all(200));
  cv::GaussianBlur(plate_540, plate_540, cv::Size(0, 0), 3.0);
  cv::resize(plate_540, plate_1080, {1920, 1080}, 0, 0, cv::INTER_LINEAR);
  SilhouetteDetector small(SceneOptions(1, 540)), large(SceneOptions(2, 540));
  small.SeedBackground(plate_540);
  large.SeedBackground(plate_1080);
  const cv::Scalar colour(40, 40, 110);
  const Noise noise_540(plate_540.size(), rng), noise_1080(plate_1080.size(), rng);
  int both = 0;
  for (int f = 0; f < 6; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const StickPose pose = WalkPose(f);
    cv::Mat frame_540 = plate_540.clone(), frame_1080 = plate_1080.clone();
    DrawStickFigure(frame_540, pose, colour);
    DrawStickFigure(frame_1080, DoubledPose(pose), colour);
    const Detection a = small.Detect(noise_540.Add(frame_540, f));
    const Detection b = large.Detect(noise_1080.Add(frame_1080, f));
    ASSERT_EQ(a.report.status, DetectionStatus::kOk);
    ASSERT_EQ(b.report.status, DetectionStatus::kOk);
    EXPECT_EQ(b.image.size(), cv::Size(1920, 1080));  // the overlay draws on the full frame
    EXPECT_LT(cv::norm(b.report.centroid_px - Doubled(a.report.centroid_px)), kTwiceCentroidBoundPx);
    EXPECT_NEAR(b.report.blob_area_px, 4.0 * a.report.blob_area_px, kTwiceAreaBound * b.report.blob_area_px);
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      SCOPED_TRACE(j);
      if (!a.observation.visible[j] || !b.observation.visible[j]) continue;
      ++both;
      EXPECT_LT(cv::norm(Point(b.observation, j) - Doubled(Point(a.observation, j))), kTwiceBoundPx);
    }
  }
  EXPECT_GE(both, 6 * 5);  // 34 of 36 measured
}

// min_blob_area_px is in frame pixels: squares of the 540p scene with a
// 500-px minimum and of the 1080p scene (twice the side) with a 2000-px
// minimum give the same blobs, whether the 1080p frame is scaled to 540 rows
// or not. Unconverted (2000 working pixels), the scaled 1080p frame would
// keep the 60-px square alone.
TEST(WorkingSize, MinBlobAreaBehavesTheSameAtBothSizes) {
  const auto squares = [](int scale) {
    cv::Mat mask = cv::Mat::zeros(540 * scale, 960 * scale, CV_8UC1);
    int x = 40;
    for (int side : {15, 22, 25, 35, 60}) {
      cv::rectangle(mask, cv::Rect(x * scale, 200 * scale, side * scale, side * scale), cv::Scalar(255), cv::FILLED);
      x += side + 40;
    }
    return mask;
  };
  DetectorOptions o540 = Options(540), o1080 = Options(540), o1080_full = Options(0);
  for (DetectorOptions* o : {&o540, &o1080, &o1080_full}) {
    o->follow_target = false;
    o->open_kernel_px = 0;
    o->close_kernel_px = 0;
  }
  o540.min_blob_area_px = 500;
  o1080.min_blob_area_px = o1080_full.min_blob_area_px = 2000;
  const Detection a = SilhouetteDetector(o540).DetectInMask(squares(1));
  const Detection b = SilhouetteDetector(o1080).DetectInMask(squares(2));
  const Detection c = SilhouetteDetector(o1080_full).DetectInMask(squares(2));
  EXPECT_EQ(a.report.num_blobs, 3);  // 25, 35 and 60 px sides: 576, 1156 and 3481 px by the contour
  EXPECT_EQ(b.report.num_blobs, a.report.num_blobs);
  EXPECT_EQ(c.report.num_blobs, a.report.num_blobs);
  EXPECT_NEAR(b.report.blob_area_px, c.report.blob_area_px, 0.05 * c.report.blob_area_px);
  EXPECT_EQ(b.report.blob_box, c.report.blob_box);
}

// The --target point is in frame pixels: at 1080p it picks the blob under it
// and the reason quotes it as given.
TEST(WorkingSize, TheTargetPointIsInFramePixels) {
  cv::Mat mask = cv::Mat::zeros(1080, 1920, CV_8UC1);
  StickPose left, right;
  left.hip = {500, 600};
  left.height = 700;
  right = left;
  right.hip.x = 1400;
  right.height = 600;
  DrawStickFigure(mask, left, cv::Scalar(255));
  DrawStickFigure(mask, right, cv::Scalar(255));
  DetectorOptions o = Options(480);
  o.target_x_px = 1400;
  o.target_y_px = 600;
  const Detection d = SilhouetteDetector(o).DetectInMask(mask);
  ASSERT_EQ(d.report.status, DetectionStatus::kSeveralBlobs);
  EXPECT_LT(std::abs(d.report.centroid_px.x - 1400), 30) << d.report.centroid_px;
  EXPECT_NE(d.report.target_reason.find("(1400, 600)"), std::string::npos) << d.report.target_reason;
  o.target_x_px = 500;
  EXPECT_LT(std::abs(SilhouetteDetector(o).DetectInMask(mask).report.centroid_px.x - 500), 30);
}

// Two frame sizes that share a working size (640x360 and 480x270 at 120
// rows: both 213x120) still restart the background model.
TEST(WorkingSize, AnotherFrameSizeRestartsTheModel) {
  DetectorOptions o = Options(120);
  o.warmup_frames = 2;
  SilhouetteDetector detector(o);
  const cv::Mat large(360, 640, CV_8UC3, cv::Scalar::all(90));
  const cv::Mat small_frame(270, 480, CV_8UC3, cv::Scalar::all(90));
  ASSERT_EQ(detector.ToWorkingSize(large).size(), detector.ToWorkingSize(small_frame).size());
  EXPECT_EQ(detector.Detect(large).report.status, DetectionStatus::kWarmingUp);
  EXPECT_EQ(detector.Detect(large).report.status, DetectionStatus::kWarmingUp);
  EXPECT_EQ(detector.Detect(large).report.status, DetectionStatus::kNoPerson);
  EXPECT_EQ(detector.Detect(small_frame).report.status, DetectionStatus::kWarmingUp);
  // A plate at the working size leaves the frame size to the first frame.
  detector.SeedBackground(detector.ToWorkingSize(large));
  EXPECT_EQ(detector.Detect(large).report.status, DetectionStatus::kNoPerson);
  EXPECT_THROW(detector.SeedBackground(large, {small_frame}), std::invalid_argument);
}

}  // namespace
}  // namespace hgpt::vision
