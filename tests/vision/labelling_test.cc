// Labelling alone (vision/labelling.h) on hand-built peaks: a blob 200 px
// tall whose box is (100, 50)-(199, 249), centroid (150, 150), filled
// silhouette; the peaks are placed where each rule should (or should not)
// take them.
#include "vision/labelling.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/mocap/extremities.h"

namespace hgpt::vision {
namespace {

struct Peak {
  double x, y, prominence;
};

// The blob, moved by `shift`, with `peaks` (shifted too).
// The star-skeleton peaks of `r`, moved by `shift`, their distances from its centroid.
void AddPeaks(const std::vector<Peak>& peaks, cv::Point2d shift, DetectorReport* r) {
  for (const Peak& p : peaks) {
    StarPeak s;
    s.point_px = cv::Point2d(p.x, p.y) + shift;
    s.distance_px = std::hypot(s.point_px.x - r->centroid_px.x, s.point_px.y - r->centroid_px.y);
    s.prominence_px = p.prominence;
    r->peaks.push_back(s);
  }
}

DetectorReport Blob(const std::vector<Peak>& peaks, cv::Point2d shift = {0, 0}) {
  DetectorReport r;
  r.status = DetectionStatus::kOk;
  r.num_blobs = 1;
  r.blob_box = cv::Rect(100 + cvRound(shift.x), 50 + cvRound(shift.y), 100, 200);
  r.centroid_px = cv::Point2d(150, 150) + shift;
  r.silhouette = cv::Mat::zeros(320, 640, CV_8UC1);
  cv::rectangle(r.silhouette, r.blob_box, cv::Scalar(255), cv::FILLED);
  AddPeaks(peaks, shift, &r);
  return r;
}

FrameObservation Label(ExtremityLabeller& labeller, const DetectorReport& report) {
  FrameObservation o;
  o.frame_index = 77;
  o.time_ns = 88;
  labeller.Label(report, &o);
  EXPECT_EQ(o.frame_index, 77u);
  EXPECT_EQ(o.time_ns, 88);
  return o;
}

void ExpectAt(const FrameObservation& o, int label, double x, double y) {
  SCOPED_TRACE(kExtremityNames[label]);
  ASSERT_TRUE(o.visible[label]);
  EXPECT_EQ(o.points_px[label], Vec2(x, y));
}

// Head, both hands and both feet where a person has them.
const std::vector<Peak> kStanding = {{150, 52, 30}, {195, 120, 12}, {180, 248, 24}, {120, 248, 48}, {105, 120, 6}};

TEST(ExtremityLabeller, GeometricRuleWithoutHistory) {
  ExtremityLabeller labeller;
  const FrameObservation o = Label(labeller, Blob(kStanding));
  ExpectAt(o, kHeadIndex, 150, 52);
  ExpectAt(o, kLeftHandIndex, 105, 120);  // smaller image x
  ExpectAt(o, kRightHandIndex, 195, 120);
  ExpectAt(o, kLeftFootIndex, 120, 248);
  ExpectAt(o, kRightFootIndex, 180, 248);
  // Confidence: prominence / (0.12 * 200 px), at most 1.
  EXPECT_DOUBLE_EQ(o.confidence[kHeadIndex], 1.0);
  EXPECT_DOUBLE_EQ(o.confidence[kLeftHandIndex], 0.25);
  EXPECT_DOUBLE_EQ(o.confidence[kRightHandIndex], 0.5);
  EXPECT_DOUBLE_EQ(o.confidence[kLeftFootIndex], 1.0);
  EXPECT_DOUBLE_EQ(o.confidence[kRightFootIndex], 1.0);
  // Pelvis: the fixed fraction, 0.39 of the way from the head top (52) to
  // the blob bottom (249), in the middle of the silhouette's run on that row
  // (pelvis_shape_test.cc tests the leg split).
  ExpectAt(o, kPelvisIndex, 149.5, std::lround(52 + 0.39 * (249 - 52)));
  EXPECT_DOUBLE_EQ(o.confidence[kPelvisIndex], 1.0);
  EXPECT_EQ(labeller.LastPelvis().source, PelvisSource::kHeightFraction);
  for (int j = 0; j < kNumExtremities; ++j) EXPECT_TRUE(labeller.HasTrack(j)) << j;
}

TEST(ExtremityLabeller, EachRuleRejectsWhatItShould) {
  const LabellingOptions options;
  {
    SCOPED_TRACE("the head too far below the blob top: a shoulder");
    ExtremityLabeller labeller(options);
    const FrameObservation o = Label(labeller, Blob({{150, 110, 30}, {120, 248, 30}}));
    EXPECT_FALSE(o.visible[kHeadIndex]);
    EXPECT_EQ(o.points_px[kHeadIndex], Vec2::Zero());
    EXPECT_EQ(o.confidence[kHeadIndex], 0.0);
    // Pelvis from the blob top, with half the confidence.
    ExpectAt(o, kPelvisIndex, 149.5, std::lround(50 + 0.39 * (249 - 50)));
    EXPECT_DOUBLE_EQ(o.confidence[kPelvisIndex], 0.5);
    EXPECT_FALSE(labeller.HasTrack(kHeadIndex));
  }
  {
    SCOPED_TRACE("the head off the body axis");
    ExtremityLabeller labeller(options);
    EXPECT_FALSE(Label(labeller, Blob({{210, 52, 30}})).visible[kHeadIndex]);
  }
  {
    SCOPED_TRACE("a hand beside the head (a shoulder corner) is no hand");
    ExtremityLabeller labeller(options);
    const FrameObservation o = Label(labeller, Blob({{150, 52, 30}, {185, 70, 30}}));
    EXPECT_TRUE(o.visible[kHeadIndex]);
    EXPECT_FALSE(o.visible[kLeftHandIndex]);
    EXPECT_FALSE(o.visible[kRightHandIndex]);
  }
  {
    SCOPED_TRACE("one hand: its side of the centroid picks the label");
    ExtremityLabeller labeller(options);
    const FrameObservation o = Label(labeller, Blob({{150, 52, 30}, {196, 130, 30}}));
    EXPECT_FALSE(o.visible[kLeftHandIndex]);
    ExpectAt(o, kRightHandIndex, 196, 130);
  }
  {
    SCOPED_TRACE("three hand candidates: the two most prominent; three feet: the two lowest");
    // The third foot candidate is left to the hands, and loses on prominence.
    ExtremityLabeller labeller(options);
    const FrameObservation o = Label(
        labeller, Blob({{150, 52, 30}, {100, 110, 5}, {102, 140, 20}, {198, 125, 9}, {110, 200, 3}, {130, 240, 10},
                        {170, 246, 10}}));
    ExpectAt(o, kLeftHandIndex, 102, 140);
    ExpectAt(o, kRightHandIndex, 198, 125);
    ExpectAt(o, kLeftFootIndex, 130, 240);
    ExpectAt(o, kRightFootIndex, 170, 246);
  }
  {
    SCOPED_TRACE("a tip on the image border is where the body is cut off");
    ExtremityLabeller labeller(options);
    DetectorReport r = Blob({{150, 52, 30}, {120, 248, 30}});
    r.silhouette = r.silhouette(cv::Rect(0, 0, 640, 249)).clone();  // the image ends just below the feet
    EXPECT_FALSE(Label(labeller, r).visible[kLeftFootIndex]);
  }
  ExtremityLabeller labeller(options);
  FrameObservation o;
  DetectorReport no_silhouette = Blob(kStanding);
  no_silhouette.silhouette.release();
  EXPECT_THROW(labeller.Label(no_silhouette, &o), std::invalid_argument);
}

// A side view reaching forward: both hands on the image left, 40 px apart
// vertically, swapping their image x order. Labelling by x alone would swap
// the labels half-way; the tracks keep each label on its hand.
TEST(ExtremityLabeller, TracksKeepLabelsWhenTheXOrderSwaps) {
  ExtremityLabeller labeller;
  int swapped_x = 0;
  for (int f = 0; f <= 12; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const double upper_x = 60 + 3 * f, lower_x = 96 - 3 * f;  // 60 -> 96, 96 -> 60
    const FrameObservation o = Label(labeller, Blob({{150, 52, 30}, {upper_x, 100, 20}, {lower_x, 140, 20}}));
    ExpectAt(o, kLeftHandIndex, upper_x, 100);
    ExpectAt(o, kRightHandIndex, lower_x, 140);
    swapped_x += upper_x > lower_x ? 1 : 0;
  }
  EXPECT_GE(swapped_x, 6);
  // Without history the geometric rule labels by x again.
  labeller.Reset();
  ExpectAt(Label(labeller, Blob({{150, 52, 30}, {96, 100, 20}, {60, 140, 20}})), kLeftHandIndex, 60, 140);
}

// Offsets are measured from the centroid: a body moving across the image
// keeps its labels, however fast.
TEST(ExtremityLabeller, ABodyMovingAcrossTheImageKeepsItsLabels) {
  ExtremityLabeller labeller;
  for (int f = 0; f < 5; ++f) {
    const FrameObservation o = Label(labeller, Blob(kStanding, {90.0 * f, 5.0 * f}));
    for (int j = 0; j < kNumTrackedPoints; ++j) EXPECT_TRUE(o.visible[j]) << "frame " << f << " " << j;
    ExpectAt(o, kLeftHandIndex, 105 + 90.0 * f, 120 + 5.0 * f);
  }
}

// A point farther than max_jump (0.3 x 200 = 60 px) from its prediction is
// not the tracked point: not visible, and the track goes on unseen. (The
// Kalman gate rejects it too; extremity_filter_test.cc tests the gate.)
TEST(ExtremityLabeller, AJumpBeyondMaxJumpIsNotVisible) {
  ExtremityLabeller labeller;
  Label(labeller, Blob(kStanding));
  // The right foot jumps 70 px outwards; the left one stays.
  std::vector<Peak> jumped = kStanding;
  jumped[2] = {250, 248, 24};  // was the right foot at x 180
  const FrameObservation o = Label(labeller, Blob(jumped));
  ExpectAt(o, kLeftFootIndex, 120, 248);
  EXPECT_FALSE(o.visible[kRightFootIndex]);
  EXPECT_EQ(o.confidence[kRightFootIndex], 0.0);
  EXPECT_TRUE(labeller.HasTrack(kRightFootIndex));
  // Back where it was: the track takes it again.
  ExpectAt(Label(labeller, Blob(kStanding)), kRightFootIndex, 180, 248);

  LabellingOptions tolerant;
  tolerant.max_jump = 0.5;
  tolerant.kalman_gate_chi2 = 1e9;
  ExtremityLabeller wide(tolerant);
  Label(wide, Blob(kStanding));
  EXPECT_TRUE(Label(wide, Blob(jumped)).visible[kRightFootIndex]);
}

// A label unseen for more than max_track_gap_frames forgets its history.
TEST(ExtremityLabeller, TracksForgetAfterTheGap) {
  LabellingOptions options;
  options.max_track_gap_frames = 3;
  ExtremityLabeller labeller(options);
  Label(labeller, Blob(kStanding));
  for (int i = 0; i < 3; ++i) labeller.SkipFrame();
  for (int j = 0; j < kNumExtremities; ++j) EXPECT_TRUE(labeller.HasTrack(j)) << j;
  labeller.SkipFrame();
  for (int j = 0; j < kNumExtremities; ++j) EXPECT_FALSE(labeller.HasTrack(j)) << j;

  // Frames where a label is not found count too: the hands vanish, the rest stays.
  Label(labeller, Blob(kStanding));
  const std::vector<Peak> no_hands = {{150, 52, 30}, {180, 248, 24}, {120, 248, 48}};
  for (int i = 0; i < 3; ++i) Label(labeller, Blob(no_hands));
  EXPECT_TRUE(labeller.HasTrack(kLeftHandIndex));
  Label(labeller, Blob(no_hands));
  EXPECT_FALSE(labeller.HasTrack(kLeftHandIndex));
  EXPECT_FALSE(labeller.HasTrack(kRightHandIndex));
  EXPECT_TRUE(labeller.HasTrack(kHeadIndex));
  EXPECT_FALSE(labeller.HasTrack(-1));
  EXPECT_FALSE(labeller.HasTrack(kNumExtremities));

  // With a gap of 0 one frame unseen is enough.
  options.max_track_gap_frames = 0;
  ExtremityLabeller forgetful(options);
  Label(forgetful, Blob(kStanding));
  forgetful.SkipFrame();
  EXPECT_FALSE(forgetful.HasTrack(kHeadIndex));
}

// With one foot found and both tracked, it goes to the nearer prediction,
// not to the side of the centroid it is on.
TEST(ExtremityLabeller, OnePointOfATrackedPairGoesToTheNearerPrediction) {
  const std::vector<Peak> wide_stance = {{150, 52, 30}, {120, 248, 30}, {200, 248, 30}};
  const std::vector<Peak> one_foot = {{150, 52, 30}, {155, 246, 30}};  // right of the centroid, nearer the left foot
  ExtremityLabeller fresh;
  ExpectAt(Label(fresh, Blob(one_foot)), kRightFootIndex, 155, 246);
  ExtremityLabeller labeller;
  Label(labeller, Blob(wide_stance));
  const FrameObservation o = Label(labeller, Blob(one_foot));
  ExpectAt(o, kLeftFootIndex, 155, 246);
  EXPECT_FALSE(o.visible[kRightFootIndex]);
}

// docs/detector.md: A body cut by the image border. The 100 x 200 blob moved
// so that its box reaches each border of the 640 x 320 mask in turn: cut at a
// side or the bottom, the frame has no pelvis (the extremities stay); cut at
// the top, or inside the image, it has one; with the rule off, always.
TEST(ExtremityLabeller, ABodyCutBySideOrBottomHasNoPelvis) {
  const std::vector<Peak> peaks{{150, 55, 40}, {125, 245, 40}, {175, 245, 40}};
  struct Case {
    cv::Point2d shift;
    bool cut;
    bool below;  // cut by the bottom row
  };
  const std::vector<Case> cases{{{0, 0}, false, false},   {{-100, 0}, true, false}, {{440, 0}, true, false},
                                {{0, 70}, true, true},     {{0, -50}, false, false}, {{439, 69}, false, false}};
  for (const Case& c : cases) {
    SCOPED_TRACE("shift " + std::to_string(c.shift.x) + ", " + std::to_string(c.shift.y));
    const DetectorReport r = Blob(peaks, c.shift);
    EXPECT_EQ(CutBySideOrBottom(r.blob_box, r.silhouette.size()), c.cut);
    EXPECT_EQ(CutByBottom(r.blob_box, r.silhouette.size()), c.below);
    LabellingOptions o;
    ExtremityLabeller on(o);
    const FrameObservation seen = Label(on, r);
    EXPECT_EQ(seen.visible[kPelvisIndex], !c.cut);
    // The head, and both feet unless the bottom row cuts the body: its
    // lowest tips are then not known to be feet, nor hands.
    EXPECT_TRUE(seen.visible[kHeadIndex]);
    EXPECT_EQ(seen.NumVisibleExtremities(), c.below ? 1 : 3);
    o.no_pelvis_when_cut = false;
    o.no_feet_when_cut_below = false;
    ExtremityLabeller off(o);
    const FrameObservation all = Label(off, r);
    EXPECT_TRUE(all.visible[kPelvisIndex]);
    EXPECT_EQ(all.NumVisibleExtremities(), 3);
  }
}

// A walker who comes towards the camera and out of the bottom of the
// picture: the frames before the cut have feet, tracked; on the cut frames
// their tracks are not reported at their predictions either.
TEST(ExtremityLabeller, FeetTrackedBeforeTheBottomCutAreNotReportedOnIt) {
  const std::vector<Peak> peaks{{150, 55, 40}, {125, 245, 40}, {175, 245, 40}};
  LabellingOptions o;
  o.predicted_frames = 3;
  ExtremityLabeller labeller(o);
  for (int t = 0; t < 4; ++t) {
    const FrameObservation seen = Label(labeller, Blob(peaks, {0.0, 10.0 * t}));
    ASSERT_TRUE(seen.visible[kLeftFootIndex] && seen.visible[kRightFootIndex]) << t;
  }
  const FrameObservation cut = Label(labeller, Blob(peaks, {0.0, 70.0}));
  EXPECT_FALSE(cut.visible[kLeftFootIndex]);
  EXPECT_FALSE(cut.visible[kRightFootIndex]);
  EXPECT_TRUE(cut.visible[kHeadIndex]);
}

// A person standing close under the camera with the head on the top row:
// the head's tip there is a cut, but still the head (within half its
// width), and the hand holding a sheet beside the shoulder is not.
DetectorReport HeadOnTopRow(int head_width_px) {
  DetectorReport r;
  r.status = DetectionStatus::kOk;
  r.num_blobs = 1;
  r.silhouette = cv::Mat::zeros(320, 640, CV_8UC1);
  cv::rectangle(r.silhouette, cv::Rect(100, 20, 101, 231), cv::Scalar(255), cv::FILLED);
  cv::rectangle(r.silhouette, cv::Rect(150 - head_width_px / 2, 0, head_width_px, 20), cv::Scalar(255), cv::FILLED);
  r.blob_box = cv::boundingRect(r.silhouette);
  r.centroid_px = cv::Point2d(150, 135);
  AddPeaks({{150, 0, 40}, {195, 60, 30}, {125, 245, 40}, {175, 245, 40}}, {0, 0}, &r);
  return r;
}

TEST(ExtremityLabeller, AHeadOnTheTopRowIsStillTheHead) {
  EXPECT_EQ(TopRowRunWidth(HeadOnTopRow(31).silhouette, 150.0), 31.0);
  EXPECT_EQ(TopRowRunWidth(HeadOnTopRow(31).silhouette, 300.0), 0.0);
  EXPECT_EQ(TopRowRunWidth(HeadOnTopRow(31).silhouette, -5.0), 0.0);  // clamped to column 0, not set
  EXPECT_THROW(TopRowRunWidth(cv::Mat(), 0.0), std::invalid_argument);
  {
    ExtremityLabeller labeller;  // 31 px of a 251 px blob: 0.12, a head
    const FrameObservation o = Label(labeller, HeadOnTopRow(31));
    ExpectAt(o, kHeadIndex, 150, 0);
    // With less confidence: the head may reach above the picture.
    LabellingOptions full;
    full.top_row_head_confidence = 1.0;
    ExtremityLabeller full_labeller(full);
    const FrameObservation f = Label(full_labeller, HeadOnTopRow(31));
    EXPECT_GT(f.confidence[kHeadIndex], 0.0);
    EXPECT_DOUBLE_EQ(o.confidence[kHeadIndex], 0.5 * f.confidence[kHeadIndex]);
  }
  {
    LabellingOptions off;
    off.head_on_top_row_max_width = 0.0;  // every tip on the top row a cut: the sheet is taken for the head
    ExtremityLabeller labeller(off);
    ExpectAt(Label(labeller, HeadOnTopRow(31)), kHeadIndex, 195, 60);
  }
  {
    ExtremityLabeller labeller;  // 61 px, 0.24: shoulders cut by the top, not a head
    const FrameObservation o = Label(labeller, HeadOnTopRow(61));
    EXPECT_FALSE(o.visible[kHeadIndex] && o.points_px[kHeadIndex] == Vec2(150, 0));
  }
}

TEST(LabellingOptions, BadFieldsAreNamed) {
  EXPECT_TRUE(LabellingOptions{}.Check(nullptr));
  const auto expect_bad = [](const LabellingOptions& o, const std::string& field) {
    std::string error;
    EXPECT_FALSE(o.Check(&error)) << field;
    EXPECT_EQ(error.rfind(field, 0), 0u) << error;
    EXPECT_FALSE(o.Check(nullptr));
    EXPECT_THROW(ExtremityLabeller{o}, OptionsError);
  };
  LabellingOptions o;
  o.full_confidence_prominence = 0.0;
  expect_bad(o, "full_confidence_prominence");
  o = {};
  o.head_max_below_top = 1.0;
  expect_bad(o, "head_max_below_top");
  o = {};
  o.hand_min_distance_from_head = -0.1;
  expect_bad(o, "hand_min_distance_from_head");
  o = {};
  o.pelvis_height_fraction = 0.0;
  expect_bad(o, "pelvis_height_fraction");
  o = {};
  o.max_jump = std::nan("");
  expect_bad(o, "max_jump");
  o = {};
  o.max_track_gap_frames = -1;
  expect_bad(o, "max_track_gap_frames");
  o = {};
  o.head_on_top_row_max_width = 1.0;
  expect_bad(o, "head_on_top_row_max_width");
  o = {};
  o.top_row_head_confidence = 0.0;
  expect_bad(o, "top_row_head_confidence");
}

}  // namespace
}  // namespace hgpt::vision
