// Scoring against hand marks (core/eval/video_marks.h) on a made-up track
// and marks whose figures are worked out by hand in the comments.
#include "core/eval/video_marks.h"

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace hgpt {
namespace {

// Frame 0: height 200 (head (100,100) to the lower foot tip (100,300));
// frame 5: no feet, so the clip's median height, (200 + 300) / 2 = 250;
// frame 9: height 300.
VideoMarks Marks() {
  VideoMarks m;
  m.path = "made_up.json";
  m.image_width = 1000;
  m.image_height = 1000;
  m.view = ViewRange{80.0, 100.0, 0.0, 20.0};
  FrameMarks f0;
  f0.frame = 0;
  f0.head_top = Vec2(100, 100);
  f0.pelvis = Vec2(100, 200);
  f0.hands = {Vec2(80, 200), Vec2(120, 210)};
  f0.foot_tips = {Vec2(100, 300), Vec2(130, 280)};
  FrameMarks f5;
  f5.frame = 5;
  f5.head_top = Vec2(200, 100);
  f5.pelvis = Vec2(200, 200);
  f5.hands = {Vec2(180, 200), std::nullopt};
  FrameMarks f9;
  f9.frame = 9;
  f9.head_top = Vec2(300, 50);
  f9.pelvis = Vec2(300, 200);
  f9.foot_tips = {Vec2(300, 350), Vec2(310, 340)};
  m.frames = {f0, f5, f9};
  return m;
}

StageFramePoints Frame(uint64_t index) {
  StageFramePoints p;
  p.frame = index;
  return p;
}

void Set(StageFramePoints* p, int index, double u, double v) {
  p->points_px[index] = Vec2(u, v);
  p->visible[index] = true;
}

// The detector: frame 0 head 5 px off; hands given swapped (1 and 10 px off
// with the swap, 42 and 45 px without); only the right foot, 6 px from the
// first foot mark (the swapped assignment); pelvis 30 px off. Nothing in
// frame 5. Frame 9: head 30 px off, exactly 0.1 x 300.
StagePoints Detector() {
  StagePoints s{"detector", {}};
  StageFramePoints f0 = Frame(0);
  Set(&f0, kHeadIndex, 103, 104);
  Set(&f0, kLeftHandIndex, 121, 210);
  Set(&f0, kRightHandIndex, 80, 190);
  Set(&f0, kRightFootIndex, 100, 306);
  Set(&f0, kPelvisIndex, 100, 230);
  StageFramePoints f9 = Frame(9);
  Set(&f9, kHeadIndex, 300, 80);
  s.frames = {f0, f9};
  return s;
}

// The estimate: frame 0 exact but the left foot, 3 px from the second foot
// mark; view (90, 10) inside the range. Frame 9: no point, view (120, 0),
// 20 degrees from the range's edge at theta 100.
StagePoints Estimate() {
  StagePoints s{"estimate", {}};
  StageFramePoints f0 = Frame(0);
  Set(&f0, kHeadIndex, 100, 100);
  Set(&f0, kLeftHandIndex, 120, 210);
  Set(&f0, kRightHandIndex, 80, 200);
  Set(&f0, kLeftFootIndex, 130, 283);
  Set(&f0, kRightFootIndex, 100, 300);
  Set(&f0, kPelvisIndex, 100, 200);
  f0.has_view = true;
  f0.view = {90, 10};
  StageFramePoints f9 = Frame(9);
  f9.has_view = true;
  f9.view = {120, 0};
  s.frames = {f0, f9};
  return s;
}

TEST(VideoMarksScore, WorkedExample) {
  const VideoScore score = ScoreAgainstMarks(Marks(), {Detector(), Estimate()});
  EXPECT_EQ(score.marked_frames, 3);
  EXPECT_EQ(score.frames_with_feet_height, 2);
  EXPECT_DOUBLE_EQ(score.median_height_px, 250.0);
  ASSERT_EQ(score.stages.size(), 2u);

  const StageScore& d = score.stages[0];
  EXPECT_EQ(d.name, "detector");
  // Marked: 6 in frame 0, 3 in frame 5, 4 in frame 9. Reported: 5 + 0 + 1.
  // Correct (<= 0.1 h): head 5, hands 1 and 10, foot 6 (h 200), head 30 (h 300).
  EXPECT_EQ(d.all.marked, 13);
  EXPECT_EQ(d.all.reported, 6);
  EXPECT_EQ(d.all.correct, 5);
  EXPECT_DOUBLE_EQ(d.all.Pck(), 5.0 / 13.0);
  EXPECT_DOUBLE_EQ(d.all.MeanPx(), (5.0 + 1.0 + 10.0 + 6.0 + 30.0 + 30.0) / 6.0);
  EXPECT_DOUBLE_EQ(d.all.MeanHeightFraction(), ((5.0 + 1.0 + 10.0 + 6.0 + 30.0) / 200.0 + 30.0 / 300.0) / 6.0);
  EXPECT_EQ(d.hands.marked, 3);
  EXPECT_EQ(d.hands.correct, 2);
  EXPECT_DOUBLE_EQ(d.hands.MeanPx(), 5.5);
  EXPECT_EQ(d.foot_tips.marked, 4);
  EXPECT_EQ(d.foot_tips.reported, 1);
  EXPECT_DOUBLE_EQ(d.foot_tips.MeanPx(), 6.0);
  EXPECT_EQ(d.pelvis.marked, 3);
  EXPECT_EQ(d.pelvis.reported, 1);
  EXPECT_EQ(d.pelvis.correct, 0);
  EXPECT_DOUBLE_EQ(d.pelvis.MeanPx(), 30.0);
  EXPECT_DOUBLE_EQ(d.pelvis.MeanHeightFraction(), 0.15);
  EXPECT_EQ(d.view_frames, 0);  // the detector estimates no view
  ASSERT_EQ(d.frames.size(), 3u);
  EXPECT_EQ(d.frames[1].height_source, HeightSource::kClipMedian);
  EXPECT_DOUBLE_EQ(d.frames[1].height_px, 250.0);
  EXPECT_EQ(d.frames[2].height_source, HeightSource::kFeet);
  EXPECT_DOUBLE_EQ(d.frames[2].height_px, 300.0);
  // Frame 0's foot tips: the first mark matched (6 px), the second not reported.
  ASSERT_EQ(d.frames[0].points.size(), 6u);
  EXPECT_EQ(d.frames[0].points[3].point, "foot_tip");
  EXPECT_DOUBLE_EQ(*d.frames[0].points[3].error_px, 6.0);
  EXPECT_FALSE(d.frames[0].points[4].error_px.has_value());

  const StageScore& e = score.stages[1];
  EXPECT_EQ(e.all.marked, 13);
  EXPECT_EQ(e.all.reported, 6);
  EXPECT_EQ(e.all.correct, 6);
  EXPECT_DOUBLE_EQ(e.all.MeanPx(), 0.5);
  EXPECT_EQ(e.view_frames, 2);
  EXPECT_NEAR(e.mean_view_error_deg, 10.0, 1e-9);
  EXPECT_NEAR(e.max_view_error_deg, 20.0, 1e-9);
  // Two view frames: the later half is the second (frame 9, 20 degrees).
  EXPECT_NEAR(e.late_view_error_deg, 20.0, 1e-9);
  EXPECT_NEAR(e.final_view_error_deg, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(*e.frames[0].view_error_deg, 0.0);
  EXPECT_FALSE(e.frames[1].view_error_deg.has_value());  // frame 5 was not tracked
}

TEST(VideoMarksScore, AFramesOwnViewOverridesTheClips) {
  // Frame 9's estimate is at (120, 0): 20 degrees outside the clip's range,
  // inside a frame range of its own [110, 130] x [-5, 5], and 10 degrees
  // from the single view (120, 10) along a meridian.
  VideoMarks marks = Marks();
  marks.frames[2].view = ViewRange{110.0, 130.0, -5.0, 5.0};
  StageScore e = ScoreAgainstMarks(marks, {Estimate()}).stages[0];
  EXPECT_DOUBLE_EQ(*e.frames[0].view_error_deg, 0.0);  // frame 0 keeps the clip's range
  EXPECT_NEAR(*e.frames[2].view_error_deg, 0.0, 1e-12);
  marks.frames[2].view = ViewRange{120.0, 120.0, 10.0, 10.0};
  e = ScoreAgainstMarks(marks, {Estimate()}).stages[0];
  EXPECT_NEAR(*e.frames[2].view_error_deg, 10.0, 1e-9);
  // Without a clip range, only the frames with their own view are scored.
  marks.view.reset();
  e = ScoreAgainstMarks(marks, {Estimate()}).stages[0];
  EXPECT_EQ(e.view_frames, 1);
  EXPECT_FALSE(e.frames[0].view_error_deg.has_value());
  EXPECT_NEAR(e.mean_view_error_deg, 10.0, 1e-9);
  EXPECT_NEAR(e.late_view_error_deg, 10.0, 1e-9);  // one frame is its own later half
  EXPECT_NEAR(e.final_view_error_deg, 10.0, 1e-9);
}

// The later half of the view frames: with five, the last three (the start's
// wrong views are the first two). Views on the equator, errors along it.
TEST(VideoMarksScore, TheLateViewErrorIsTheMeanOverTheLaterHalf) {
  VideoMarks marks;
  marks.path = "five.json";
  marks.image_width = marks.image_height = 1000;
  marks.view = ViewRange{90.0, 90.0, 0.0, 0.0};
  StagePoints estimate{"estimate", {}};
  const double errors[5] = {150.0, 40.0, 30.0, 2.0, 4.0};
  for (int i = 0; i < 5; ++i) {
    FrameMarks f;
    f.frame = static_cast<uint64_t>(10 * i);
    f.head_top = Vec2(100, 100);
    f.foot_tips = {Vec2(100, 300), std::nullopt};
    marks.frames.push_back(f);
    StageFramePoints p = Frame(f.frame);
    p.has_view = true;
    p.view = {90.0 + errors[i], 0.0};
    estimate.frames.push_back(p);
  }
  const StageScore e = ScoreAgainstMarks(marks, {estimate}).stages[0];
  EXPECT_EQ(e.view_frames, 5);
  EXPECT_NEAR(e.mean_view_error_deg, (150.0 + 40.0 + 30.0 + 2.0 + 4.0) / 5.0, 1e-9);
  EXPECT_NEAR(e.late_view_error_deg, (30.0 + 2.0 + 4.0) / 3.0, 1e-9);
  EXPECT_NEAR(e.final_view_error_deg, 4.0, 1e-9);
  EXPECT_NEAR(e.max_view_error_deg, 150.0, 1e-9);
}

TEST(VideoMarksScore, PckThresholdIsAParameter) {
  // At 0.2 h the detector's pelvis (30 px, h 200) counts; at 0.02 h only the hand 1 px off.
  EXPECT_EQ(ScoreAgainstMarks(Marks(), {Detector()}, 0.2).stages[0].all.correct, 6);
  EXPECT_EQ(ScoreAgainstMarks(Marks(), {Detector()}, 0.02).stages[0].all.correct, 1);
  EXPECT_THROW(ScoreAgainstMarks(Marks(), {Detector()}, 0.0), std::invalid_argument);
}

TEST(VideoMarksScore, APelvisShiftMovesOnlyThePelvisByAFractionOfTheHeight) {
  // The detector's pelvis is 30 px below its mark at h 200; a shift of
  // -0.15 h moves it onto the mark (error 0); +0.05 h makes it 40 px.
  StagePoints up = Detector();
  up.pelvis_shift_height = Vec2(0.0, -0.15);
  StagePoints down = Detector();
  down.pelvis_shift_height = Vec2(0.0, 0.05);
  StagePoints side = Detector();
  side.pelvis_shift_height = Vec2(0.2, -0.15);  // 40 px to the right
  const VideoScore score = ScoreAgainstMarks(Marks(), {up, down, side});
  EXPECT_NEAR(score.stages[0].pelvis.MeanPx(), 0.0, 1e-12);
  EXPECT_EQ(score.stages[0].pelvis.correct, 1);
  EXPECT_NEAR(score.stages[1].pelvis.MeanPx(), 40.0, 1e-12);
  EXPECT_NEAR(score.stages[2].pelvis.MeanPx(), 40.0, 1e-12);
  EXPECT_EQ(score.stages[2].pelvis_shift_height, Vec2(0.2, -0.15));
  // Every other point is scored as without a shift.
  const VideoScore plain = ScoreAgainstMarks(Marks(), {Detector()});
  for (const VideoScore* s : {&score}) {
    EXPECT_DOUBLE_EQ(s->stages[0].head_top.MeanPx(), plain.stages[0].head_top.MeanPx());
    EXPECT_DOUBLE_EQ(s->stages[0].hands.MeanPx(), plain.stages[0].hands.MeanPx());
    EXPECT_DOUBLE_EQ(s->stages[0].foot_tips.MeanPx(), plain.stages[0].foot_tips.MeanPx());
  }
}

TEST(VideoMarksScore, NoHeightIsAnInputErrorNamingTheMarks) {
  VideoMarks m = Marks();
  for (FrameMarks& f : m.frames) f.foot_tips = {std::nullopt, std::nullopt};
  try {
    ScoreAgainstMarks(m, {Detector()});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("made_up.json: no marked frame has head_top and a foot tip"),
              std::string::npos)
        << e.what();
  }
}

TEST(VideoMarksScore, StageFramesOutOfOrderAreAProgrammingError) {
  StagePoints s = Detector();
  std::swap(s.frames[0], s.frames[1]);
  EXPECT_THROW(ScoreAgainstMarks(Marks(), {s}), std::invalid_argument);
}

TEST(ViewRangeDistance, InsideOutsideAndWrap) {
  const ViewRange wrap{350.0, 10.0, -10.0, 10.0};
  EXPECT_DOUBLE_EQ(ViewRangeDistanceDeg({0, 0}, wrap), 0.0);
  EXPECT_DOUBLE_EQ(ViewRangeDistanceDeg({355, 5}, wrap), 0.0);
  EXPECT_NEAR(ViewRangeDistanceDeg({20, 0}, wrap), 10.0, 1e-9);
  EXPECT_NEAR(ViewRangeDistanceDeg({340, 0}, wrap), 10.0, 1e-9);
  // Opposite the range the corners are nearer than the middle of its edge:
  // over the top, (10, 10) is 165.9 degrees away, (10, 0) 170.
  EXPECT_NEAR(ViewRangeDistanceDeg({180, 0}, wrap), ViewDistanceDeg({180, 0}, {10, 10}), 1e-9);
  EXPECT_LT(ViewRangeDistanceDeg({180, 0}, wrap), 166.0);
  const ViewRange side{80.0, 100.0, 0.0, 20.0};
  EXPECT_NEAR(ViewRangeDistanceDeg({90, 50}, side), 30.0, 1e-9);
  EXPECT_NEAR(ViewRangeDistanceDeg({90, -30}, side), 30.0, 1e-9);
  EXPECT_NEAR(ViewRangeDistanceDeg({0, 90}, side), 70.0, 1e-9);  // from the pole, to the top parallel
  // Past a corner: the nearest view is the corner (100, 20).
  EXPECT_NEAR(ViewRangeDistanceDeg({110, 30}, side), ViewDistanceDeg({110, 30}, {100, 20}), 1e-9);
  // Beside a meridian at high latitude the nearest point is not at the same
  // elevation: (120, 60) is nearer (100, p) with p above 60 (clamped to the range here: 70).
  const ViewRange tall{80.0, 100.0, 0.0, 70.0};
  EXPECT_LT(ViewRangeDistanceDeg({120, 60}, tall), ViewDistanceDeg({120, 60}, {100, 60}));
  // A point: [v, v] x [p, p] is the great-circle distance to (v, p).
  const ViewRange point{45.0, 45.0, 10.0, 10.0};
  EXPECT_NEAR(ViewRangeDistanceDeg({100, -20}, point), ViewDistanceDeg({100, -20}, {45, 10}), 1e-9);
  // The whole circle of azimuths at one elevation.
  const ViewRange ring{0.0, 360.0, 0.0, 0.0};
  EXPECT_NEAR(ViewRangeDistanceDeg({123, 40}, ring), 40.0, 1e-9);
  EXPECT_DOUBLE_EQ(ViewRangeDistanceDeg({360, 0}, ViewRange{300, 360, 0, 0}), 0.0);
}

}  // namespace
}  // namespace hgpt
