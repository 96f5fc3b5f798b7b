// Segmentation alone (vision/segmentation.h): masks with known blobs for the
// cleaning and blob selection, synthetic frames of a static scene for the
// background model and the exposure compensation.
#include "vision/segmentation.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/common/error.h"

namespace hgpt::vision {
namespace {

const cv::Size kSize(320, 240);

// Options with no morphology, so blobs keep their drawn pixels.
SegmentationOptions Raw() {
  SegmentationOptions o;
  o.open_kernel_px = 0;
  o.close_kernel_px = 0;
  return o;
}

int Count(const cv::Mat& mask) { return cv::countNonZero(mask); }

TEST(MaskToBinary, AnyNonZeroChannelOfAnyDepthIsForeground) {
  cv::Mat bgr = cv::Mat::zeros(kSize, CV_8UC3);
  bgr.at<cv::Vec3b>(10, 20) = {0, 0, 1};
  bgr.at<cv::Vec3b>(30, 40) = {9, 0, 0};
  const cv::Mat binary = MaskToBinary(bgr);
  EXPECT_EQ(binary.type(), CV_8UC1);
  EXPECT_EQ(Count(binary), 2);
  EXPECT_EQ(binary.at<uchar>(10, 20), 255);
  EXPECT_EQ(binary.at<uchar>(30, 40), 255);
  cv::Mat as_float = cv::Mat::zeros(kSize, CV_32FC1);
  as_float.at<float>(5, 5) = 0.001f;
  EXPECT_EQ(Count(MaskToBinary(as_float)), 1);
  cv::Mat bgra = cv::Mat::zeros(kSize, CV_16UC4);
  bgra.at<cv::Vec4w>(7, 7) = {0, 0, 0, 1};
  EXPECT_EQ(Count(MaskToBinary(bgra)), 1);
  EXPECT_THROW(MaskToBinary(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(MaskToBinary(cv::Mat::zeros(4, 4, CV_8UC(5))), std::invalid_argument);
}

TEST(CleanForeground, ThresholdDropsShadowsOpeningSpecksClosingGaps) {
  cv::Mat raw = cv::Mat::zeros(kSize, CV_8UC1);
  cv::rectangle(raw, cv::Rect(40, 40, 60, 100), cv::Scalar(255), cv::FILLED);   // the person, cut in two ...
  cv::rectangle(raw, cv::Rect(40, 144, 60, 60), cv::Scalar(255), cv::FILLED);   // ... by a 4 px gap
  cv::rectangle(raw, cv::Rect(200, 40, 60, 60), cv::Scalar(127), cv::FILLED);   // a shadow
  raw.at<uchar>(20, 300) = 255;                                                 // a speck

  SegmentationOptions o;
  const cv::Mat clean = CleanForeground(raw, o);
  EXPECT_EQ(clean.type(), CV_8UC1);
  EXPECT_EQ(clean.at<uchar>(70, 230), 0) << "shadow kept";
  EXPECT_EQ(clean.at<uchar>(20, 300), 0) << "speck kept";
  EXPECT_EQ(clean.at<uchar>(142, 70), 255) << "gap not closed";
  EXPECT_EQ(clean.at<uchar>(100, 70), 255);

  const cv::Mat untouched = CleanForeground(raw, Raw());
  EXPECT_EQ(untouched.at<uchar>(20, 300), 255);
  EXPECT_EQ(untouched.at<uchar>(142, 70), 0);
  EXPECT_EQ(untouched.at<uchar>(70, 230), 0);
  o = Raw();
  o.foreground_threshold = 100;  // shadows count as foreground
  EXPECT_EQ(CleanForeground(raw, o).at<uchar>(70, 230), 255);
}

TEST(SelectPersonBlob, NothingInAnEmptyMask) {
  const DetectorReport r = SelectPersonBlob(cv::Mat::zeros(kSize, CV_8UC1), Raw());
  EXPECT_EQ(r.status, DetectionStatus::kNoPerson);
  EXPECT_EQ(r.num_blobs, 0);
  EXPECT_EQ(r.foreground.size(), kSize);
  EXPECT_EQ(Count(r.foreground), 0);
  EXPECT_TRUE(r.silhouette.empty());
  EXPECT_TRUE(r.contour.empty());
  EXPECT_TRUE(r.peaks.empty());
  EXPECT_THROW(SelectPersonBlob(cv::Mat::zeros(kSize, CV_8UC3), Raw()), std::invalid_argument);
}

// A rectangle: its pixel contour encloses (w - 1) x (h - 1), its centroid is
// the middle of its pixels.
TEST(SelectPersonBlob, ARectangleGivesItsBoxCentroidAndContour) {
  cv::Mat mask = cv::Mat::zeros(kSize, CV_8UC1);
  const cv::Rect box(50, 30, 41, 101);
  cv::rectangle(mask, box, cv::Scalar(255), cv::FILLED);
  const DetectorReport r = SelectPersonBlob(mask, Raw());
  EXPECT_EQ(r.status, DetectionStatus::kOk);
  EXPECT_EQ(r.num_blobs, 1);
  EXPECT_EQ(r.blob_box, box);
  EXPECT_DOUBLE_EQ(r.blob_area_px, 40.0 * 100.0);
  EXPECT_NEAR(r.centroid_px.x, 70.0, 1e-9);
  EXPECT_NEAR(r.centroid_px.y, 80.0, 1e-9);
  EXPECT_EQ(r.contour.size(), 2u * (40 + 100));
  EXPECT_EQ(cv::norm(r.silhouette, mask, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(r.foreground, mask, cv::NORM_INF), 0.0);
  EXPECT_TRUE(r.peaks.empty());
}

TEST(SelectPersonBlob, HolesAreFilledOnlyWhenAsked) {
  cv::Mat mask = cv::Mat::zeros(kSize, CV_8UC1);
  cv::rectangle(mask, cv::Rect(50, 30, 60, 120), cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(70, 60, 20, 30), cv::Scalar(0), cv::FILLED);  // clothes of the background's colour
  SegmentationOptions o = Raw();
  const DetectorReport filled = SelectPersonBlob(mask, o);
  EXPECT_EQ(filled.silhouette.at<uchar>(75, 80), 255);
  EXPECT_EQ(filled.foreground.at<uchar>(75, 80), 255);
  o.fill_holes = false;
  const DetectorReport holed = SelectPersonBlob(mask, o);
  EXPECT_EQ(holed.silhouette.at<uchar>(75, 80), 0);
  EXPECT_EQ(holed.foreground.at<uchar>(75, 80), 0);
  EXPECT_EQ(holed.blob_box, filled.blob_box);
  EXPECT_EQ(holed.status, DetectionStatus::kOk);
}

// The largest blob is the person; a second one of at least
// several_blobs_min_fraction of its area makes the status several_blobs;
// blobs below min_blob_area_px are not counted.
TEST(SelectPersonBlob, TheLargestBlobAndTheSeveralBlobsRule) {
  const auto run = [](int second_height) {
    cv::Mat mask = cv::Mat::zeros(kSize, CV_8UC1);
    cv::rectangle(mask, cv::Rect(20, 20, 51, 201), cv::Scalar(255), cv::FILLED);              // 50 x 200 = 10000
    cv::rectangle(mask, cv::Rect(200, 20, 51, second_height + 1), cv::Scalar(255), cv::FILLED);  // 50 x h
    cv::rectangle(mask, cv::Rect(290, 200, 11, 11), cv::Scalar(255), cv::FILLED);             // 100 < 400: noise
    return SelectPersonBlob(mask, Raw());
  };
  const DetectorReport several = run(60);  // 3000 = 30 %
  EXPECT_EQ(several.status, DetectionStatus::kSeveralBlobs);
  EXPECT_EQ(several.num_blobs, 2);
  EXPECT_EQ(several.blob_box, cv::Rect(20, 20, 51, 201));
  EXPECT_EQ(several.silhouette.at<uchar>(40, 220), 0);
  EXPECT_EQ(several.foreground.at<uchar>(40, 220), 255);
  EXPECT_EQ(several.foreground.at<uchar>(205, 295), 0);
  const DetectorReport clutter = run(20);  // 1000 = 10 %
  EXPECT_EQ(clutter.status, DetectionStatus::kOk);
  EXPECT_EQ(clutter.num_blobs, 2);
  SegmentationOptions o = Raw();
  o.several_blobs_min_fraction = 0.05;
  cv::Mat mask = cv::Mat::zeros(kSize, CV_8UC1);
  cv::rectangle(mask, cv::Rect(20, 20, 51, 201), cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(200, 20, 51, 21), cv::Scalar(255), cv::FILLED);
  EXPECT_EQ(SelectPersonBlob(mask, o).status, DetectionStatus::kSeveralBlobs);
}

TEST(SegmentForeground, IsCleaningThenBlobSelection) {
  cv::Mat raw = cv::Mat::zeros(kSize, CV_8UC1);
  cv::ellipse(raw, cv::Point(160, 120), cv::Size(40, 90), 0, 0, 360, cv::Scalar(255), cv::FILLED);
  cv::rectangle(raw, cv::Rect(10, 10, 30, 30), cv::Scalar(127), cv::FILLED);
  const SegmentationOptions o;
  const DetectorReport a = SegmentForeground(raw, o);
  const DetectorReport b = SelectPersonBlob(CleanForeground(raw, o), o);
  EXPECT_EQ(a.status, DetectionStatus::kOk);
  EXPECT_EQ(a.num_blobs, 1);
  EXPECT_EQ(a.blob_box, b.blob_box);
  EXPECT_EQ(a.blob_area_px, b.blob_area_px);
  EXPECT_EQ(a.centroid_px, b.centroid_px);
  EXPECT_EQ(a.contour, b.contour);
  EXPECT_EQ(cv::norm(a.silhouette, b.silhouette, cv::NORM_INF), 0.0);
}

// A textured background of values spread over the whole range.
cv::Mat Scene() {
  cv::Mat scene(kSize, CV_8UC3);
  for (int y = 0; y < scene.rows; ++y) {
    for (int x = 0; x < scene.cols; ++x) {
      const int v = (x * 255 / (scene.cols - 1) + ((y / 16) % 2) * 40) % 256;
      scene.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(v), cv::saturate_cast<uchar>(255 - v),
                                            cv::saturate_cast<uchar>(40 + v / 2));
    }
  }
  return scene;
}

// What auto-exposure does: a tone curve, stronger in the shadows.
cv::Mat Brighter(const cv::Mat& bgr) {
  cv::Mat lut(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v) lut.at<uchar>(v) = cv::saturate_cast<uchar>(255.0 * std::pow(v / 255.0, 0.75));
  cv::Mat out;
  cv::LUT(bgr, lut, out);
  return out;
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3.0;
}

TEST(MatchExposure, ADarkPatchOfTheBackgroundThatTheFrameShowsWhiteDoesNotBendTheCurve) {
  // The background holds a person's dark clothes (a clip's median) where the
  // frame shows the white wall: the darkest bin's frame median is 240. The
  // curve stays the identity elsewhere (it once dropped every darker bin
  // after it and mapped 126 to 44).
  cv::Mat reference(240, 320, CV_8UC3);
  for (int y = 0; y < reference.rows; ++y)
    for (int x = 0; x < reference.cols; ++x) reference.at<cv::Vec3b>(y, x) = cv::Vec3b::all(20 + (x * 210) / 319);
  cv::Mat frame = reference.clone();
  reference(cv::Rect(100, 60, 40, 60)).setTo(cv::Scalar::all(4));
  frame(cv::Rect(100, 60, 40, 60)).setTo(cv::Scalar::all(240));
  const cv::Mat matched = MatchExposure(frame, reference);
  cv::Mat diff;
  cv::absdiff(matched, frame, diff);
  diff(cv::Rect(100, 60, 40, 60)).setTo(cv::Scalar::all(0));
  double worst = 0.0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  EXPECT_LE(worst, 4.0);
}

TEST(MatchExposure, UndoesAToneCurveDespiteAPersonInTheFrame) {
  const cv::Mat reference = Scene();
  cv::Mat frame = Brighter(reference);
  cv::rectangle(frame, cv::Rect(140, 40, 40, 160), cv::Scalar(30, 30, 60), cv::FILLED);  // 8 % of the frame
  const cv::Mat matched = MatchExposure(frame, reference);
  const cv::Rect left(0, 0, 130, kSize.height), right(190, 0, kSize.width - 190, kSize.height);
  EXPECT_GT(MeanAbsDiff(frame(left), reference(left)), 15.0);
  EXPECT_LT(MeanAbsDiff(matched(left), reference(left)), 2.5);
  EXPECT_LT(MeanAbsDiff(matched(right), reference(right)), 2.5);
  // The person stays far from the background.
  EXPECT_GT(MeanAbsDiff(matched(cv::Rect(145, 45, 30, 150)), reference(cv::Rect(145, 45, 30, 150))), 40.0);

  // A flat reference has one bin per channel: the frame comes back as it is.
  const cv::Mat flat(kSize, CV_8UC3, cv::Scalar::all(128));
  const cv::Mat same = MatchExposure(frame, flat);
  EXPECT_EQ(same.data, frame.data);
  EXPECT_THROW(MatchExposure(frame, reference(cv::Rect(0, 0, 10, 10))), std::invalid_argument);
  EXPECT_THROW(MatchExposure(cv::Mat(kSize, CV_8UC1, cv::Scalar(1)), reference), std::invalid_argument);
}

class BackgroundModelTest : public ::testing::TestWithParam<BackgroundMethod> {
 protected:
  SegmentationOptions Options() const {
    SegmentationOptions o;
    o.background_method = GetParam();
    o.warmup_frames = 10;
    return o;
  }
};

TEST_P(BackgroundModelTest, WarmsUpThenSeparatesAnObject) {
  BackgroundModel model(Options());
  const cv::Mat scene = Scene();
  EXPECT_FALSE(model.IsWarmedUp());
  for (int i = 0; i < 10; ++i) {
    const BackgroundResult r = model.Apply(scene);
    EXPECT_EQ(r.restarted, i == 0) << i;
    EXPECT_TRUE(r.warming_up) << i;
    EXPECT_TRUE(r.raw_mask.empty()) << i;
  }
  EXPECT_TRUE(model.IsWarmedUp());
  EXPECT_EQ(model.FramesLearned(), 10);
  const BackgroundResult empty = model.Apply(scene);
  EXPECT_FALSE(empty.warming_up);
  EXPECT_FALSE(empty.restarted);
  ASSERT_EQ(empty.raw_mask.size(), kSize);
  EXPECT_EQ(empty.raw_mask.type(), CV_8UC1);
  EXPECT_LT(Count(empty.raw_mask), 50);

  cv::Mat frame = scene.clone();
  const cv::Rect object(100, 50, 50, 120);
  cv::rectangle(frame, object, cv::Scalar(20, 200, 20), cv::FILLED);
  const BackgroundResult r = model.Apply(frame);
  cv::Mat fg;
  cv::compare(r.raw_mask, 200, fg, cv::CMP_GE);
  EXPECT_GT(Count(fg(object)), 0.95 * object.area());
  EXPECT_LT(Count(fg) - Count(fg(object)), 100);
  // The mask's blob is the object.
  const DetectorReport report = SegmentForeground(r.raw_mask, Options());
  EXPECT_EQ(report.status, DetectionStatus::kOk);
  EXPECT_LE((report.blob_box & object).area(), object.area());
  EXPECT_GT((report.blob_box & object).area(), 0.95 * object.area());
}

// A patch at 0.6 of the scene's brightness, its chroma kept, is shadow at
// OpenCV's threshold 0.5 and foreground at 0.7: the option reaches the
// subtractor, for MOG2 and KNN alike.
TEST_P(BackgroundModelTest, TheShadowThresholdSetsHowDarkAShadowMayBe) {
  const cv::Mat scene = Scene();
  cv::Mat frame = scene.clone();
  const cv::Rect patch(100, 50, 50, 120);
  frame(patch).convertTo(frame(patch), -1, 0.6);
  const auto shadow_and_foreground = [&](double threshold) {
    SegmentationOptions o = Options();
    o.compensate_exposure = false;
    o.shadow_threshold = threshold;
    BackgroundModel model(o);
    for (int i = 0; i < 10; ++i) model.Apply(scene);
    const cv::Mat raw = model.Apply(frame).raw_mask(patch);
    return std::pair<int, int>(cv::countNonZero(raw == 127), cv::countNonZero(raw == 255));
  };
  const auto [shadow_05, foreground_05] = shadow_and_foreground(0.5);
  EXPECT_GT(shadow_05, 0.9 * patch.area());
  EXPECT_LT(foreground_05, 0.05 * patch.area());
  const auto [shadow_07, foreground_07] = shadow_and_foreground(0.7);
  EXPECT_LT(shadow_07, 0.05 * patch.area());
  EXPECT_GT(foreground_07, 0.9 * patch.area());
}

TEST_P(BackgroundModelTest, LearnCountsTowardsTheWarmUpAndANewSizeRestarts) {
  BackgroundModel model(Options());
  const cv::Mat scene = Scene();
  EXPECT_TRUE(model.Learn(scene));
  for (int i = 1; i < 10; ++i) EXPECT_FALSE(model.Learn(scene, 0.5));
  EXPECT_TRUE(model.IsWarmedUp());
  EXPECT_FALSE(model.Apply(scene).warming_up);

  cv::Mat small;
  cv::resize(scene, small, cv::Size(160, 120));
  const BackgroundResult r = model.Apply(small);
  EXPECT_TRUE(r.restarted);
  EXPECT_TRUE(r.warming_up);
  EXPECT_FALSE(model.IsWarmedUp());
  EXPECT_EQ(model.FramesLearned(), 1);

  model.Reset();
  EXPECT_FALSE(model.IsWarmedUp());
  EXPECT_EQ(model.FramesLearned(), 0);
  EXPECT_TRUE(model.Apply(small).restarted);

  // Grey and float frames are converted.
  EXPECT_NO_THROW(model.Apply(cv::Mat(120, 160, CV_8UC1, cv::Scalar(3))));
  EXPECT_NO_THROW(model.Apply(cv::Mat(120, 160, CV_32FC3, cv::Scalar::all(0.5))));
  EXPECT_THROW(model.Apply(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(model.Learn(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(model.Learn(small, 1.5), std::invalid_argument);
  EXPECT_THROW(model.Learn(small, -0.5), std::invalid_argument);
}

// A global brightness change after the warm-up is taken for foreground
// unless the exposure is matched to the background image first.
TEST_P(BackgroundModelTest, ExposureCompensationKeepsABrighterSceneBackground) {
  const cv::Mat scene = Scene();
  const cv::Mat brighter = Brighter(scene);
  for (const bool compensate : {true, false}) {
    SCOPED_TRACE(compensate ? "compensated" : "not compensated");
    SegmentationOptions o = Options();
    o.compensate_exposure = compensate;
    BackgroundModel model(o);
    for (int i = 0; i < 10; ++i) model.Apply(scene);
    const BackgroundResult r = model.Apply(brighter);
    cv::Mat fg;
    cv::compare(r.raw_mask, o.foreground_threshold, fg, cv::CMP_GE);
    const double fraction = static_cast<double>(Count(fg)) / kSize.area();
    if (compensate) {
      EXPECT_LT(fraction, 0.02);
    } else {
      EXPECT_GT(fraction, 0.3);
    }
  }
}

// A model at half the working size gives a mask of the frame's size, with
// only the model's labels, that matches the full-size mask but for a band
// of about one model pixel (two frame pixels) along the object's edge;
// seeded from a plate the same. A bound at or above the frame's height
// leaves the model at the frame's size: the same mask bit for bit.
TEST_P(BackgroundModelTest, AScaledModelGivesTheFramesMaskAtACoarserEdge) {
  const cv::Mat scene = Scene();
  cv::Mat frame = scene.clone();
  const cv::Rect object(101, 51, 49, 119);  // odd corners: not on the half-size grid
  cv::rectangle(frame, object, cv::Scalar(20, 200, 20), cv::FILLED);
  for (const bool seeded : {false, true}) {
    SCOPED_TRACE(seeded ? "seeded" : "learned");
    std::array<cv::Mat, 3> fg;
    for (int k = 0; k < 3; ++k) {
      SegmentationOptions o = Options();
      o.background_height_px = std::array<int, 3>{0, kSize.height / 2, kSize.height}[k];
      BackgroundModel model(o);
      if (seeded) {
        model.Seed(scene, {scene, scene});
      } else {
        for (int i = 0; i < 10; ++i) model.Apply(scene);
      }
      const BackgroundResult r = model.Apply(frame);
      ASSERT_EQ(r.raw_mask.size(), kSize);
      ASSERT_EQ(r.raw_mask.type(), CV_8UC1);
      cv::Mat other;  // anything but 0, 127 and 255
      cv::Mat is0 = r.raw_mask == 0, is127 = r.raw_mask == 127, is255 = r.raw_mask == 255;
      cv::bitwise_not(is0 | is127 | is255, other);
      EXPECT_EQ(Count(other), 0);
      cv::compare(r.raw_mask, o.foreground_threshold, fg[k], cv::CMP_GE);
    }
    EXPECT_GT(Count(fg[0](object)), 0.95 * object.area());
    cv::Mat differ;
    cv::bitwise_xor(fg[0], fg[1], differ);
    // Away from the edge (2 px inside and outside) the two agree.
    cv::Mat band = cv::Mat::zeros(kSize, CV_8UC1);
    cv::rectangle(band, cv::Rect(object.x - 2, object.y - 2, object.width + 4, object.height + 4), 255, cv::FILLED);
    cv::rectangle(band, cv::Rect(object.x + 2, object.y + 2, object.width - 4, object.height - 4), 0, cv::FILLED);
    cv::Mat outside_band;
    cv::bitwise_and(differ, ~band, outside_band);
    EXPECT_LT(Count(outside_band), 50);
    EXPECT_GT(Count(fg[1](object)), 0.9 * object.area());
    cv::bitwise_xor(fg[0], fg[2], differ);
    EXPECT_EQ(Count(differ), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, BackgroundModelTest,
                         ::testing::Values(BackgroundMethod::kMog2, BackgroundMethod::kKnn));

TEST(SegmentationOptions, BadFieldsAreNamed) {
  EXPECT_TRUE(SegmentationOptions{}.Check(nullptr));
  const auto expect_bad = [](const SegmentationOptions& o, const std::string& field) {
    std::string error;
    EXPECT_FALSE(o.Check(&error)) << field;
    EXPECT_EQ(error.rfind(field, 0), 0u) << error;
    EXPECT_FALSE(o.Check(nullptr));
    EXPECT_THROW(BackgroundModel{o}, OptionsError);
  };
  SegmentationOptions o;
  o.history = 0;
  expect_bad(o, "history");
  o = {};
  o.warmup_learning_rate = 1.5;
  expect_bad(o, "warmup_learning_rate");
  o = {};
  o.learning_rate = -0.5;
  expect_bad(o, "learning_rate");
  o = {};
  o.background_height_px = 59;
  expect_bad(o, "background_height_px");
  o = {};
  o.background_height_px = -1;
  expect_bad(o, "background_height_px");
  o = {};
  o.foreground_threshold = 256;
  expect_bad(o, "foreground_threshold");
  o = {};
  o.close_kernel_px = -1;
  expect_bad(o, "close_kernel_px");
  o = {};
  o.several_blobs_min_fraction = 0.0;
  expect_bad(o, "several_blobs_min_fraction");
  o = {};
  o.knn_dist2_threshold = std::nan("");
  expect_bad(o, "knn_dist2_threshold");
  for (const double t : {0.0, 1.0, std::nan("")}) {
    o = {};
    o.shadow_threshold = t;
    expect_bad(o, "shadow_threshold");
  }
}

}  // namespace
}  // namespace hgpt::vision
