// eval video's pieces (pipeline/eval_video.h): the estimate's six points are
// the ones the overlay draws, the stage-points sink keeps both stages, the
// marks are checked against the video, and the table and JSON carry the score.
#include "pipeline/eval_video.h"

#include <gtest/gtest.h>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "pipeline/render_trial.h"
#include "pipeline/reprojection.h"
#include "tests/test_data.h"

namespace hgpt::pipeline {
namespace {

struct Posed {
  Skeleton skeleton;
  SkeletonPose pose;
};

Posed RestPose() {
  Posed p;
  p.skeleton = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  p.skeleton.ForwardKinematics(VecX::Zero(p.skeleton.NumChannels()), &p.pose);
  return p;
}

TrackedFrame Frame(const SkeletonPose& pose, bool started) {
  TrackedFrame f;
  f.pose = pose;
  f.estimate.started = started;
  f.estimate.view = {60.0, 10.0};
  f.estimate.scale_px_per_m = 120.0;
  f.detection.observation.frame_index = 7;
  f.detection.observation.points_px[kPelvisIndex] = Vec2(300.0, 200.0);
  f.detection.observation.visible[kPelvisIndex] = true;
  f.detection.observation.points_px[kHeadIndex] = Vec2(301.0, 20.0);
  f.detection.observation.visible[kHeadIndex] = true;
  return f;
}

TEST(EvalVideo, EstimatePointsAreTheOverlaysBoneTips) {
  const Posed p = RestPose();
  const ExtremityJoints joints = FindExtremityJoints(p.skeleton);
  const TrackedFrame f = Frame(p.pose, true);
  const auto points = ReprojectedTrackedPoints(f, joints);
  ASSERT_TRUE(points.has_value());
  const ReprojectedBones bones = ReprojectPose(f.pose, f.estimate.view, f.estimate.scale_px_per_m, Vec2(300.0, 200.0));
  for (int j = 0; j < kNumTrackedPoints; ++j) {
    const int joint = joints.joint[j];
    const Vec2 drawn = joints.use_tip[j] ? bones.tip_px[joint] : bones.start_px[joint];
    EXPECT_NEAR(((*points)[j] - drawn).norm(), 0.0, 1e-9) << kExtremityNames[j];
  }
  EXPECT_NEAR(((*points)[kPelvisIndex] - Vec2(300.0, 200.0)).norm(), 0.0, 1e-9);  // the anchor
  EXPECT_LT((*points)[kHeadIndex].y(), 200.0 - 60.0);  // the head top ~0.6 m above the pelvis at 120 px/m
}

TEST(EvalVideo, BothStagesAreScoredAtTheMiddleOfTheHipsAsTheMarksAre) {
  const Posed p = RestPose();
  const HipJoints hips = FindHipJoints(p.skeleton);
  TrackedFrame f = Frame(p.pose, true);
  // The estimate: the middle of the drawn starts of lfemur and rfemur.
  const ReprojectedBones bones = ReprojectPose(f.pose, f.estimate.view, f.estimate.scale_px_per_m, Vec2(300.0, 200.0));
  const Vec2 drawn = 0.5 * (bones.start_px[hips.left] + bones.start_px[hips.right]);
  const auto mid = ReprojectedMidHipPx(f, hips);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR((*mid - drawn).norm(), 0.0, 1e-9);
  EXPECT_GT(mid->y(), 200.0 + 8.0);  // ~0.1 m below the root at 120 px/m, seen from 10 degrees up
  EXPECT_FALSE(ReprojectedMidHipPx(Frame(p.pose, false), hips).has_value());
  // The sink puts it in the estimate's pelvis slot and keeps the detector's
  // root, to be moved down by the rest pose's drop when scored.
  HierarchicalModelSet models;
  models.skeleton = p.skeleton;
  StagePointsSink sink(models);
  sink.Write(f);
  ASSERT_EQ(sink.estimate().frames.size(), 1u);
  EXPECT_NEAR((sink.estimate().frames[0].points_px[kPelvisIndex] - drawn).norm(), 0.0, 1e-9);
  EXPECT_EQ(sink.estimate().pelvis_shift_height, Vec2::Zero());
  EXPECT_EQ(sink.detector().frames[0].points_px[kPelvisIndex], Vec2(300.0, 200.0));
  EXPECT_DOUBLE_EQ(sink.detector().pelvis_shift_height.y(), RestMidHipDropFraction(p.skeleton));
  EXPECT_DOUBLE_EQ(sink.detector().pelvis_shift_height.x(), 0.0);
}

TEST(EvalVideo, NoEstimatePointsBeforeTheStartOrWithoutAnAnchor) {
  const Posed p = RestPose();
  const ExtremityJoints joints = FindExtremityJoints(p.skeleton);
  EXPECT_FALSE(ReprojectedTrackedPoints(Frame(p.pose, false), joints).has_value());
  TrackedFrame no_anchor = Frame(p.pose, true);
  no_anchor.detection.observation.visible[kPelvisIndex] = false;
  no_anchor.detection.report.status = vision::DetectionStatus::kNoPerson;
  EXPECT_FALSE(ReprojectedTrackedPoints(no_anchor, joints).has_value());
}

TEST(EvalVideo, MarksMustFitTheVideo) {
  VideoMarks marks;
  marks.path = "m.json";
  marks.image_width = 320;
  marks.image_height = 240;
  FrameMarks m;
  m.frame = 59;
  m.line = 4;
  marks.frames = {m};
  vision::FrameSourceInfo info;
  info.frame_size = cv::Size(320, 240);
  info.frame_count = 60;
  EXPECT_NO_THROW(CheckMarksAgainstSource(marks, info, "v.mp4"));
  info.frame_count = -1;  // unknown: checked after the run
  EXPECT_NO_THROW(CheckMarksAgainstSource(marks, info, "v.mp4"));
  info.frame_count = 59;
  try {
    CheckMarksAgainstSource(marks, info, "v.mp4");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.json:4: frame 59 is past the end of v.mp4 (59 frames, numbered from 0)");
  }
  info.frame_count = 60;
  info.frame_size = cv::Size(640, 480);
  EXPECT_THROW(CheckMarksAgainstSource(marks, info, "v.mp4"), InputError);
}

TEST(EvalVideo, TableAndJsonCarryTheScore) {
  VideoMarks marks;
  marks.path = "m.json";
  marks.image_width = 640;
  marks.image_height = 480;
  marks.view = ViewRange{80, 100, 0, 20};
  FrameMarks m;
  m.frame = 3;
  m.head_top = Vec2(100, 100);
  m.foot_tips = {Vec2(100, 300), std::nullopt};
  marks.frames = {m};
  StageFramePoints d;
  d.frame = 3;
  d.points_px[kHeadIndex] = Vec2(100, 110);
  d.visible[kHeadIndex] = true;
  StageFramePoints e = d;
  e.has_view = true;
  e.view = {120, 0};
  const VideoScore score = ScoreAgainstMarks(marks, {{"detector", {d}}, {"estimate", {e}}});
  const std::string table = FormatEvalVideoTable(score);
  EXPECT_NE(table.find("detector"), std::string::npos) << table;
  EXPECT_NE(table.find("50.0%"), std::string::npos) << table;  // head right, foot not reported
  EXPECT_NE(table.find("20.0"), std::string::npos) << table;   // the estimate's view error
  EvalVideoInfo info;
  info.video = "v.mp4";
  const nlohmann::json doc = EvalVideoJson(score, info, marks.view);
  EXPECT_EQ(doc["format"], "hgptrack-eval-video");
  EXPECT_EQ(doc["stages"].size(), 2u);
  EXPECT_DOUBLE_EQ(doc["stages"][0]["all"]["pck"].get<double>(), 0.5);
  EXPECT_TRUE(doc["stages"][0]["view"].is_null());
  EXPECT_NEAR(doc["stages"][1]["view"]["mean_error_deg"].get<double>(), 20.0, 1e-9);
  EXPECT_TRUE(doc["stages"][0]["frames"][0]["points"][1]["error_px"].is_null());
  EXPECT_TRUE(doc["view_prior"].is_null());
}

TEST(EvalVideo, MarksFromRenderedTruth) {
  TrialTruth truth;
  truth.options.rig.width = 320;
  truth.options.rig.height = 240;
  const double thetas[3] = {358.0, 1.0, 3.0};
  for (int i = 0; i < 3; ++i) {
    FrameTruth t;
    t.frame = 30 + i;  // after an empty opening
    t.view = {thetas[i], 9.0 + i};
    t.points_world.setZero();
    for (int j = 0; j < kNumTrackedPoints; ++j) {
      t.points[j].px = Vec2(100.0 + j, 50.0 + 10 * j);
      t.points[j].visible = true;
    }
    t.points[kRightHandIndex].visible = false;                 // out of the image
    t.points[kLeftFootIndex].occluded = true;                   // hidden by the body: still marked
    t.points[kRightFootIndex].px = Vec2(319.6, 100.0);          // past the last pixel centre + 0.5
    truth.frames.push_back(t);
  }
  const VideoMarks marks = MarksFromTruth(truth, 2);
  ASSERT_EQ(marks.frames.size(), 2u);  // frames 30 and 32
  EXPECT_EQ(marks.frames[0].frame, 30u);
  EXPECT_EQ(marks.frames[1].frame, 32u);
  EXPECT_EQ(*marks.frames[0].head_top, Vec2(100.0, 50.0));
  EXPECT_TRUE(marks.frames[0].hands[0].has_value());
  EXPECT_FALSE(marks.frames[0].hands[1].has_value());
  EXPECT_TRUE(marks.frames[0].foot_tips[0].has_value());
  EXPECT_FALSE(marks.frames[0].foot_tips[1].has_value());
  ASSERT_TRUE(marks.view.has_value());
  EXPECT_DOUBLE_EQ(marks.view->theta_lo_deg, 358.0);  // the short way round, through 0
  EXPECT_DOUBLE_EQ(marks.view->theta_hi_deg, 3.0);
  EXPECT_DOUBLE_EQ(marks.view->phi_lo_deg, 9.0);
  EXPECT_DOUBLE_EQ(marks.view->phi_hi_deg, 11.0);
  EXPECT_FALSE(marks.frames[0].pelvis.has_value());  // no hips in this truth
  truth.frames[0].mid_hip_px = Vec2(104.0, 110.0);     // the marks' pelvis is the middle of the hips
  EXPECT_EQ(*MarksFromTruth(truth, 2).frames[0].pelvis, Vec2(104.0, 110.0));
  truth.frames[0].points[kPelvisIndex].visible = false;  // the root out of view: no pelvis mark
  EXPECT_FALSE(MarksFromTruth(truth, 2).frames[0].pelvis.has_value());
  EXPECT_THROW(MarksFromTruth(truth, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hgpt::pipeline
