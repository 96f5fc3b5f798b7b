// Several motions in one model set (docs/design.md: Several motions): a walk
// (35_01) and a jog (35_17) on a ring of 12 views; the file round trip, the
// old one-motion files, the checks on joining motions, and the tracker's
// motion label with switching.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/common/error.h"
#include "core/eval/synthetic.h"
#include "core/eval/tracking_eval.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/concatenate.h"
#include "core/tracking/model_set_io.h"
#include "core/tracking/tracker.h"
#include "core/tracking/view_prior.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

ModelSetOptions SmallOptions() {
  ModelSetOptions o;
  o.grid.theta_step_deg = 30.0;
  o.grid.phi_min_deg = o.grid.phi_max_deg = 0.0;
  o.full_gpdm.minimize.max_iterations = 80;
  o.view_gpdm.minimize.max_iterations = 40;
  o.lift.num_restarts = 1;
  o.lift.minimize.max_iterations = 80;
  return o;
}

class MotionSwitchTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    walk_ = new Motion(ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk));
    jog_ = new Motion(ReadAmc(testing::DataPath("mocap/cmu/35_17.amc"), sk));
    models_ = new HierarchicalModelSet(
        TrainMotionSet({{"walk", {{"35_01", *walk_}}}, {"jog", {{"35_17", *jog_}}}}, SmallOptions()));
  }
  static void TearDownTestSuite() {
    delete models_;
    delete walk_;
    delete jog_;
  }
  // 45 frames of walk, then the jog, blended over 4 frames, at 30 fps.
  static ConcatenatedMotion WalkThenJog() {
    Motion walk = Subsample(*walk_, 30.0);
    walk.frames = walk.frames.topRows(45).eval();
    return ConcatenateMotions({walk, Subsample(*jog_, 30.0)}, 4);
  }
  static Motion* walk_;
  static Motion* jog_;
  static HierarchicalModelSet* models_;
};
Motion* MotionSwitchTest::walk_ = nullptr;
Motion* MotionSwitchTest::jog_ = nullptr;
HierarchicalModelSet* MotionSwitchTest::models_ = nullptr;

TEST_F(MotionSwitchTest, TheSetHoldsBothMotionsOnOneGrid) {
  ASSERT_EQ(models_->NumMotions(), 2);
  EXPECT_EQ(models_->MotionLabels(), (std::vector<std::string>{"walk", "jog"}));
  EXPECT_EQ(models_->FindMotion("jog"), 1);
  EXPECT_EQ(models_->FindMotion("run"), -1);
  const HierarchicalModelSet& jog = models_->MotionModels(1);
  EXPECT_EQ(jog.trial_names, std::vector<std::string>{"35_17"});
  EXPECT_TRUE(jog.Complete());
  EXPECT_EQ(jog.views.size(), models_->views.size());
  EXPECT_NE(jog.NumFrames(), models_->NumFrames());
  EXPECT_THROW(models_->MotionModels(2), std::out_of_range);
}

TEST_F(MotionSwitchTest, FileRoundTripKeepsEveryMotionAndTheTracking) {
  const std::string path = (std::filesystem::temp_directory_path() / "hgpt_motion_switch.hgpm").string();
  SaveModelSet(*models_, path);
  const HierarchicalModelSet loaded = LoadModelSet(path);
  std::filesystem::remove(path);
  ASSERT_EQ(loaded.MotionLabels(), models_->MotionLabels());
  for (int m = 0; m < 2; ++m) {
    EXPECT_EQ(loaded.MotionModels(m).y_all, models_->MotionModels(m).y_all);
    EXPECT_EQ(loaded.MotionModels(m).full.latent(), models_->MotionModels(m).full.latent());
    EXPECT_EQ(loaded.MotionModels(m).NumTrainedViews(), models_->MotionModels(m).NumTrainedViews());
  }
  const ConcatenatedMotion clip = WalkThenJog();
  SyntheticOptions so;
  so.view = {90.0, 0.0};
  const SyntheticClip obs = MakeSyntheticClip(clip.motion, 0, 40, so);
  TrackerOptions o;
  o.num_particles = 60;
  o.initial_view = {90.0, 0.0};
  const TrackingRun a = RunTracker(*models_, obs, TrackerKind::kHierarchical, o);
  const TrackingRun b = RunTracker(loaded, obs, TrackerKind::kHierarchical, o);
  for (size_t i = 0; i < a.estimates.size(); ++i) {
    EXPECT_EQ(a.estimates[i].y_all, b.estimates[i].y_all);
    EXPECT_EQ(a.estimates[i].motion_posterior, b.estimates[i].motion_posterior);
  }
}

TEST_F(MotionSwitchTest, AVersionOneFileLoadsAsOneUnlabelledMotion) {
  HierarchicalModelSet walk_only = models_->MotionModels(0);
  walk_only.other_motions.clear();
  ModelArchive archive = ModelSetToArchive(walk_only);
  // What a version-1 writer wrote: no num_motions, no motion label.
  auto& settings = archive.settings();
  settings.erase(std::remove_if(settings.begin(), settings.end(), [](const auto& kv) { return kv.first == "num_motions"; }),
                 settings.end());
  for (auto& kv : settings)
    if (kv.first == "model_set_version") kv.second = "1";
  ModelArchive old;
  old.settings() = settings;
  for (const ModelRecord& r : archive.records()) {
    ModelRecord copy = r;
    copy.settings.erase(std::remove_if(copy.settings.begin(), copy.settings.end(),
                                       [](const auto& kv) { return kv.first == "motion"; }),
                        copy.settings.end());
    old.Add(std::move(copy));
  }
  const HierarchicalModelSet loaded = ModelSetFromArchive(old, "old.hgpm");
  EXPECT_EQ(loaded.NumMotions(), 1);
  EXPECT_EQ(loaded.motion_label, HierarchicalModelSet::kDefaultMotionLabel);
  EXPECT_EQ(loaded.y_all, walk_only.y_all);
}

TEST_F(MotionSwitchTest, ANewerOrDamagedHeaderIsRefusedByName) {
  ModelArchive archive = ModelSetToArchive(*models_);
  for (auto& kv : archive.settings())
    if (kv.first == "model_set_version") kv.second = "3";
  try {
    ModelSetFromArchive(archive, "new.hgpm");
    FAIL() << "a version-3 file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("new.hgpm"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("version '3'"), std::string::npos) << e.what();
  }
  ModelArchive counted = ModelSetToArchive(*models_);
  for (auto& kv : counted.settings())
    if (kv.first == "num_motions") kv.second = "3";  // a third motion's records are missing
  EXPECT_THROW(ModelSetFromArchive(counted, "count.hgpm"), InputError);
}

TEST_F(MotionSwitchTest, MotionsOfAnotherSkeletonOrATakenLabelAreRefused) {
  const Skeleton other = ReadAsf(testing::DataPath("mocap/cmu/07.asf"));
  const Motion walk07 = ReadAmc(testing::DataPath("mocap/cmu/07_01.amc"), other);
  ModelSetOptions o = SmallOptions();
  o.grid.theta_step_deg = 180.0;
  HierarchicalModelSet a = TrainMotionSet({{"walk", {{"35_01", *walk_}}}}, o);
  HierarchicalModelSet b = TrainModelSet({{"07_01", walk07}}, o);
  b.motion_label = "walk07";
  try {
    a.AddMotion(b, "07_01");
    FAIL() << "a motion of subject 07 joined a set of subject 35";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another skeleton"), std::string::npos) << e.what();
  }
  HierarchicalModelSet same = a;
  EXPECT_THROW(a.AddMotion(same, "again"), InputError);  // label "walk" taken
  EXPECT_THROW(TrainMotionSet({{"walk", {}}}, o), InputError);
  EXPECT_THROW(TrainMotionSet({{"walk", {{"35_01", *walk_}}}, {"walk", {{"35_17", *jog_}}}}, o), InputError);
  EXPECT_THROW(TrainMotionSet({{"", {{"35_01", *walk_}}}}, o), InputError);
}

TEST_F(MotionSwitchTest, ThePosteriorMovesToTheJogWithinFifteenFramesOfTheSwitch) {
  const ConcatenatedMotion clip = WalkThenJog();
  SyntheticOptions so;
  so.view = {90.0, 0.0};
  const int n = clip.motion.NumFrames();
  const SyntheticClip obs = MakeSyntheticClip(clip.motion, 0, n, so);
  const int switch_frame = clip.part_start[1] + 2;  // the middle of the 4-frame blend
  TrackerOptions o;
  o.num_particles = 200;
  o.initial_view = {90.0, 0.0};
  o.fixed_view = true;
  for (uint64_t seed : {1u, 2u, 3u}) {
    o.seed = seed;
    const TrackingRun run = RunTracker(*models_, obs, TrackerKind::kHierarchical, o);
    int right_walk = 0, walk_frames = 0, right_jog = 0, jog_frames = 0;
    for (int i = 10; i < n; ++i) {
      const PoseEstimate& e = run.estimates[i];
      ASSERT_EQ(e.motion_posterior.size(), 2u);
      EXPECT_NEAR(e.motion_posterior[0] + e.motion_posterior[1], 1.0, 1e-9);
      if (i < switch_frame - 2) {
        ++walk_frames;
        right_walk += e.motion == 0;
      } else if (i >= switch_frame + 15) {
        ++jog_frames;
        right_jog += e.motion == 1;
      }
    }
    EXPECT_GE(right_walk, 0.9 * walk_frames) << "seed " << seed;
    EXPECT_GE(right_jog, 0.9 * jog_frames) << "seed " << seed;
  }
}

TEST_F(MotionSwitchTest, SwitchingGivesTheSameRunWhateverTheThreadCount) {
  const ConcatenatedMotion clip = WalkThenJog();
  SyntheticOptions so;
  so.view = {60.0, 0.0};
  const SyntheticClip obs = MakeSyntheticClip(clip.motion, 30, 40, so);
  TrackerOptions o;
  o.num_particles = 80;
  o.initial_view = {60.0, 0.0};
  o.motion_switch_probability = 0.2;
  for (TrackerKind kind : {TrackerKind::kHierarchical, TrackerKind::kBaseline}) {
    o.max_threads = 1;
    const TrackingRun one = RunTracker(*models_, obs, kind, o);
    o.max_threads = 2;
    const TrackingRun two = RunTracker(*models_, obs, kind, o);
    for (size_t i = 0; i < one.estimates.size(); ++i) {
      ASSERT_EQ(one.estimates[i].y_all, two.estimates[i].y_all) << TrackerKindName(kind) << " frame " << i;
      ASSERT_EQ(one.estimates[i].motion_posterior, two.estimates[i].motion_posterior);
      ASSERT_EQ(one.estimates[i].view.theta_deg, two.estimates[i].view.theta_deg);
    }
  }
}

TEST_F(MotionSwitchTest, AFixedMotionKeepsEveryParticleOnIt) {
  const ConcatenatedMotion clip = WalkThenJog();
  SyntheticOptions so;
  so.view = {90.0, 0.0};
  const SyntheticClip obs = MakeSyntheticClip(clip.motion, 0, 30, so);
  TrackerOptions o;
  o.num_particles = 40;
  o.initial_view = {90.0, 0.0};
  o.fixed_motion = "jog";
  const TrackingRun run = RunTracker(*models_, obs, TrackerKind::kHierarchical, o);
  for (const PoseEstimate& e : run.estimates) {
    EXPECT_EQ(e.motion, 1);
    ASSERT_EQ(e.motion_posterior.size(), 2u);
    EXPECT_EQ(e.motion_posterior[0], 0.0);
    EXPECT_NEAR(e.motion_posterior[1], 1.0, 1e-12);
  }
  o.fixed_motion = "run";
  EXPECT_THROW(MakeTracker(TrackerKind::kHierarchical, *models_, o), std::invalid_argument);
}

TEST_F(MotionSwitchTest, EachMotionHasItsOwnTrainingSpeedForTheMotionCue) {
  // The motion cue compares a particle with its own motion's speed
  // (docs/design.md 4.1, Motion cue): the jog's mean step must be its own,
  // about 2.5 times the walk's, beyond the cue's speed ratio of 1.6.
  const double walk = MeanTrainingStep(models_->MotionModels(0)).norm();
  const double jog = MeanTrainingStep(models_->MotionModels(1)).norm();
  EXPECT_NEAR(walk * models_->fps, 1.3, 0.3);  // m/s, a walk
  EXPECT_GT(jog / walk, 2.0);
  EXPECT_LT(jog / walk, 3.2);
  // The jog seen from theta = 90 at its own speed: the jog particle there
  // fits, the walk particle does not.
  MotionCueOptions co;
  co.enabled = true;
  MotionCue cue(co,
                std::vector<Vec3>{models_->fps * MeanTrainingStep(models_->MotionModels(0)),
                                  models_->fps * MeanTrainingStep(models_->MotionModels(1))},
                1000.0);
  const ViewAngles side{90.0, 0.0};
  const double lateral_px_per_frame = 200.0 * ProjectionRows(side).row(0).dot(MeanTrainingStep(models_->MotionModels(1)));
  for (int t = 0; t < 15; ++t) {
    FrameObservation obs;
    obs.visible[kPelvisIndex] = obs.visible[kHeadIndex] = true;
    obs.points_px[kPelvisIndex] = Vec2(400.0 + lateral_px_per_frame * t, 240.0);
    obs.points_px[kHeadIndex] = Vec2(400.0 + lateral_px_per_frame * t, 120.0);
    obs.time_ns = static_cast<int64_t>(t * 1e9 / 30.0);
    cue.AddObservation(obs);
    cue.AddScale(200.0);
  }
  ASSERT_TRUE(cue.Active());
  EXPECT_GT(cue.LogFactor(side, 200.0, 1), -0.05);
  EXPECT_LT(cue.LogFactor(side, 200.0, 0), cue.LogFactor(side, 200.0, 1) - 2.0);
}

}  // namespace
}  // namespace hgpt
