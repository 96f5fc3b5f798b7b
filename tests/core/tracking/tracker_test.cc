// The hierarchical and baseline trackers on a small model set learned from a
// real CMU walk (35_01 at 30 fps, a coarse view ring).
#include "core/tracking/tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/common/error.h"
#include "core/eval/metrics.h"
#include "core/eval/synthetic.h"
#include "core/eval/tracking_eval.h"
#include "core/mocap/asf_amc.h"
#include "core/tracking/latent_map.h"
#include "core/tracking/likelihood.h"
#include "core/tracking/model_set_io.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

class TrackerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    Motion walk = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk);
    ModelSetOptions o;
    o.grid.theta_step_deg = 30.0;  // a ring of 12 views at phi = 0
    o.grid.phi_min_deg = o.grid.phi_max_deg = 0.0;
    o.full_gpdm.minimize.max_iterations = 80;
    o.view_gpdm.minimize.max_iterations = 40;
    o.lift.num_restarts = 1;
    o.lift.minimize.max_iterations = 80;
    models_ = new HierarchicalModelSet(TrainModelSet({{"35_01", walk}}, o));
    motion_ = new Motion(Subsample(walk, 30.0));
  }
  static void TearDownTestSuite() {
    delete models_;
    delete motion_;
    models_ = nullptr;
    motion_ = nullptr;
  }
  static SyntheticClip Clip(double theta, int first = 0, int count = 40) {
    SyntheticOptions so;
    so.view = {theta, 0.0};
    return MakeSyntheticClip(*motion_, first, count, so);
  }
  static HierarchicalModelSet* models_;
  static Motion* motion_;
};
HierarchicalModelSet* TrackerTest::models_ = nullptr;
Motion* TrackerTest::motion_ = nullptr;

TEST_F(TrackerTest, ModelSetHasOneViewModelPerGridViewOnTheSameFrames) {
  ASSERT_EQ(models_->views.size(), 12u);
  for (const ViewModel& v : models_->views) {
    EXPECT_EQ(v.gpdm.NumFrames(), models_->NumFrames());
    EXPECT_EQ(v.gpdm.DataDim(), 10);
    EXPECT_EQ(v.lift.NumTrain(), models_->NumFrames());
    EXPECT_GT(v.mean_step, 0.0);
    EXPECT_FALSE(v.gpdm.HasVariance());  // the factors are released: O(N) memory per view
    EXPECT_FALSE(v.lift.HasVariance());
  }
}

TEST_F(TrackerTest, ConvergesToTheTruthOnTrainingObservationsAtAKnownView) {
  const SyntheticClip clip = Clip(90.0);
  TrackerOptions o;
  o.num_particles = 200;
  o.fixed_view = true;
  o.initial_view = {90.0, 0.0};
  const TrackingRun run = RunTracker(*models_, clip, TrackerKind::kHierarchical, o);
  // The motion was learned, so after the first frames the pose is close.
  MatX est(30, models_->y_all.cols());
  for (int i = 0; i < 30; ++i) est.row(i) = run.estimates[10 + i].y_all.transpose();
  const double late = RmsAngleErrorDeg(est, clip.y_all_truth.middleRows(10, 30), MovingColumns(models_->y_all));
  EXPECT_LT(late, 8.0);
  EXPECT_LT(run.view_error_deg, 1e-9);
  for (const PoseEstimate& e : run.estimates) {
    EXPECT_TRUE(e.y_all.allFinite());
    EXPECT_NEAR(e.scale_px_per_m, 200.0, 40.0);
  }
}

// docs/design.md: Frames at another rate than the models'. The same walk
// at 10 fps, tracked with the 30 fps models: stepping the dynamics three
// model frames per video frame follows the gait; one model frame per video
// frame plays it at a third of its pace.
TEST_F(TrackerTest, ATenFpsVideoStepsThreeModelFramesPerFrame) {
  const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  const Motion walk10 = Subsample(ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk), 10.0);
  SyntheticOptions so;
  so.view = {90.0, 0.0};
  const SyntheticClip clip = MakeSyntheticClip(walk10, 0, 28, so);
  ASSERT_NEAR(static_cast<double>(clip.observations.frames[1].time_ns - clip.observations.frames[0].time_ns), 1e8, 1.0);
  const auto late_error = [&](bool at_frame_time) {
    TrackerOptions o;
    o.num_particles = 200;
    o.fixed_view = true;
    o.initial_view = {90.0, 0.0};
    o.dynamics_at_frame_time = at_frame_time;
    const TrackingRun run = RunTracker(*models_, clip, TrackerKind::kHierarchical, o);
    MatX est(20, models_->y_all.cols());
    for (int i = 0; i < 20; ++i) est.row(i) = run.estimates[8 + i].y_all.transpose();
    return RmsAngleErrorDeg(est, clip.y_all_truth.middleRows(8, 20), MovingColumns(models_->y_all));
  };
  const double stepped = late_error(true), one_step = late_error(false);
  std::printf("10 fps clip, 30 fps models: late joint-angle RMS %.2f deg with the frames' times, %.2f with one "
              "model frame per frame\n",
              stepped, one_step);
  EXPECT_LT(stepped, 10.0);
  EXPECT_LT(stepped, one_step);
}

// Frame times that jump by days, or go backwards, step a bounded number of
// model frames (under UBSan: no overflowing conversion) and keep the
// estimates finite.
TEST_F(TrackerTest, FrameTimesThatJumpOrGoBackKeepTheFilterFinite) {
  SyntheticClip clip = Clip(90.0, 0, 12);
  const int64_t day_ns = 86400LL * 1000000000LL;
  for (size_t k = 0; k < clip.observations.frames.size(); ++k) {
    FrameObservation& obs = clip.observations.frames[k];
    obs.time_ns = k % 3 == 1 ? obs.time_ns + static_cast<int64_t>(k) * day_ns : (k % 3 == 2 ? 0 : obs.time_ns);
  }
  TrackerOptions o;
  o.num_particles = 50;
  o.fixed_view = true;
  o.initial_view = {90.0, 0.0};
  const TrackingRun run = RunTracker(*models_, clip, TrackerKind::kHierarchical, o);
  ASSERT_EQ(run.estimates.size(), 12u);
  for (const PoseEstimate& e : run.estimates) {
    EXPECT_TRUE(e.y_all.allFinite());
    EXPECT_TRUE(std::isfinite(e.scale_px_per_m));
  }
}

TEST_F(TrackerTest, AllObservationsMissingKeepsPredictingWithoutCollapse) {
  SyntheticClip clip = Clip(90.0);
  // Seen on the first frame only (which starts the filter), then lost.
  for (size_t i = 1; i < clip.observations.frames.size(); ++i) clip.observations.frames[i].visible.fill(false);
  for (TrackerKind kind : {TrackerKind::kHierarchical, TrackerKind::kBaseline}) {
    TrackerOptions o;
    o.num_particles = 64;
    std::unique_ptr<Tracker> t = MakeTracker(kind, *models_, o);
    const PoseEstimate first = t->Step(clip.observations.frames[0]);
    EXPECT_TRUE(first.started);
    EXPECT_TRUE(first.resampled);  // so the weights below start uniform
    for (size_t i = 1; i < clip.observations.frames.size(); ++i) {
      const PoseEstimate e = t->Step(clip.observations.frames[i]);
      ASSERT_TRUE(e.started);
      ASSERT_TRUE(e.y_all.allFinite());
      ASSERT_TRUE(std::isfinite(e.view.theta_deg) && std::isfinite(e.view.phi_deg));
      // No information: the weights stay uniform (the first frame resampled).
      EXPECT_NEAR(e.ess, 64.0, 1e-9);
      EXPECT_FALSE(e.resampled);
      EXPECT_EQ(e.observed_points, 0);
    }
  }
}

TEST_F(TrackerTest, LeadingEmptyFramesWaitAndChangeNothing) {
  const SyntheticClip clip = Clip(60.0, 0, 12);
  TrackerOptions o;
  o.num_particles = 100;
  o.seed = 5;
  o.initial_view = {70.0, 5.0};
  for (TrackerKind kind : {TrackerKind::kHierarchical, TrackerKind::kBaseline}) {
    std::unique_ptr<Tracker> direct = MakeTracker(kind, *models_, o);
    std::unique_ptr<Tracker> delayed = MakeTracker(kind, *models_, o);
    FrameObservation empty;
    for (int k = 0; k < 7; ++k) {
      empty.frame_index = k;
      const PoseEstimate e = delayed->Step(empty);
      EXPECT_FALSE(e.started);
      EXPECT_EQ(e.frame_index, static_cast<uint64_t>(k));
      EXPECT_EQ(e.view.theta_deg, 70.0);  // the prior, not a drifted view
      EXPECT_EQ(e.view.phi_deg, 5.0);
      EXPECT_EQ(e.y_all.size(), models_->y_all.cols());
      EXPECT_TRUE(e.y_all.allFinite());
    }
    for (const FrameObservation& f : clip.observations.frames) {
      const PoseEstimate a = direct->Step(f);
      const PoseEstimate b = delayed->Step(f);
      EXPECT_TRUE(b.started);
      EXPECT_EQ(a.y_all, b.y_all) << TrackerKindName(kind) << " frame " << f.frame_index;
      EXPECT_EQ(a.view.theta_deg, b.view.theta_deg);
      EXPECT_EQ(a.ess, b.ess);
    }
  }
}

TEST_F(TrackerTest, SameSeedSameResultFor1_2And8Threads) {
  SyntheticOptions so;
  so.view = {120.0, 0.0};
  so.noise_px = 2.0;
  so.drop_fraction = 0.2;
  const SyntheticClip clip = MakeSyntheticClip(*motion_, 5, 20, so);
  for (TrackerKind kind : {TrackerKind::kHierarchical, TrackerKind::kBaseline}) {
    std::vector<std::vector<PoseEstimate>> runs;
    for (int threads : {1, 2, 8}) {
      TrackerOptions o;
      o.num_particles = 300;
      o.seed = 77;
      o.initial_view = {100.0, 0.0};
      o.initial_view_spread_deg = 30.0;
      o.max_threads = threads;
      runs.push_back(RunTracker(*models_, clip, kind, o).estimates);
    }
    for (size_t r = 1; r < runs.size(); ++r) {
      ASSERT_EQ(runs[r].size(), runs[0].size());
      for (size_t i = 0; i < runs[0].size(); ++i) {
        EXPECT_EQ(runs[r][i].y_all, runs[0][i].y_all) << TrackerKindName(kind) << " frame " << i;
        EXPECT_EQ(runs[r][i].view.theta_deg, runs[0][i].view.theta_deg);
        EXPECT_EQ(runs[r][i].ess, runs[0][i].ess);
      }
    }
  }
}

TEST_F(TrackerTest, RecoversAViewItWasNotStartedAt) {
  const SyntheticClip clip = Clip(150.0, 0, 45);
  TrackerOptions o;
  o.num_particles = 400;
  o.initial_view = {100.0, 0.0};
  o.initial_view_spread_deg = 40.0;
  o.view_noise_deg = 4.0;
  const TrackingRun run = RunTracker(*models_, clip, TrackerKind::kHierarchical, o);
  double last = 0.0;
  for (int i = 35; i < 45; ++i) last += ViewDistanceDeg(run.estimates[i].view, clip.true_views[i]) / 10.0;
  EXPECT_LT(last, 20.0) << "view at the end " << run.estimates.back().view.theta_deg;
  EXPECT_GT(ViewDistanceDeg(o.initial_view, clip.true_views[0]), 45.0);
}

TEST_F(TrackerTest, LatentMapBetweenRealViewModelsKeepsTrainingFrames) {
  const std::vector<int> starts = models_->SequenceStarts();
  const MatX& a = models_->views[2].gpdm.latent();
  const MatX& b = models_->views[3].gpdm.latent();
  for (int k = 0; k < a.rows(); k += 7) {
    const LatentPoint m = MapLatentBetweenModels(a.row(k).transpose(), a, b, starts);
    EXPECT_NEAR((m - b.row(k).transpose()).norm(), 0.0, 1e-9) << k;
  }
}

TEST_F(TrackerTest, ModelSetSaveLoadGivesIdenticalTracking) {
  const auto dir = testing::TempDir("models");
  const std::string path = (dir / "set.hgpm").string();
  SaveModelSet(*models_, path);
  const HierarchicalModelSet loaded = LoadModelSet(path);
  const SyntheticClip clip = Clip(60.0, 0, 15);
  TrackerOptions o;
  o.num_particles = 50;
  o.initial_view = {60.0, 0.0};
  const TrackingRun a = RunTracker(*models_, clip, TrackerKind::kHierarchical, o);
  const TrackingRun b = RunTracker(loaded, clip, TrackerKind::kHierarchical, o);
  for (size_t i = 0; i < a.estimates.size(); ++i) EXPECT_EQ(a.estimates[i].y_all, b.estimates[i].y_all);
  // A damaged file is rejected with the file named.
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = (dir / "cut.hgpm").string();
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  try {
    LoadModelSet(cut);
    FAIL() << "truncated model set loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
  }
}

TEST(ModelSetTraining, InterruptedTrainingResumesToTheSameModels) {
  const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  Motion walk = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk);
  walk.frames = walk.frames.topRows(160).eval();
  ModelSetOptions o;
  o.grid.theta_step_deg = 60.0;
  o.grid.phi_min_deg = o.grid.phi_max_deg = 0.0;
  o.full_gpdm.minimize.max_iterations = 30;
  o.view_gpdm.minimize.max_iterations = 20;
  o.lift.num_restarts = 1;
  o.lift.minimize.max_iterations = 30;
  o.checkpoint_views = 2;
  const std::vector<TrainingTrial> trials = {{"35_01", walk}};
  const auto dir = testing::TempDir("resume");
  const std::string path = (dir / "partial.hgpm").string();
  int calls = 0;
  const HierarchicalModelSet whole = TrainModelSet(trials, o, {}, [&](const HierarchicalModelSet& partial) {
    ++calls;
    if (calls == 1) {
      EXPECT_EQ(partial.NumTrainedViews(), 2);
      SaveModelSet(partial, path);  // what an interrupted run leaves behind
    }
  });
  EXPECT_EQ(calls, 3);
  EXPECT_TRUE(whole.Complete());
  const HierarchicalModelSet partial = LoadModelSet(path);
  EXPECT_EQ(partial.NumTrainedViews(), 2);
  EXPECT_FALSE(partial.Complete());
  EXPECT_THROW(MakeTracker(TrackerKind::kHierarchical, partial, TrackerOptions()), std::invalid_argument);
  const HierarchicalModelSet resumed = TrainModelSet(trials, o, {}, {}, &partial);
  ASSERT_TRUE(resumed.Complete());
  for (size_t k = 0; k < whole.views.size(); ++k) {
    EXPECT_EQ(resumed.views[k].gpdm.latent(), whole.views[k].gpdm.latent()) << k;
    EXPECT_EQ(resumed.views[k].lift.alpha(), whole.views[k].lift.alpha()) << k;
  }
  // A set from other settings is refused.
  ModelSetOptions other = o;
  other.grid.theta_step_deg = 90.0;
  EXPECT_THROW(TrainModelSet(trials, other, {}, {}, &partial), InputError);
}

// docs/design.md: Warm-started views.
ModelSetOptions WarmStartTestOptions() {
  ModelSetOptions o;
  o.grid.theta_step_deg = 30.0;
  o.grid.phi_min_deg = o.grid.phi_max_deg = 0.0;
  o.full_gpdm.minimize.max_iterations = 30;
  o.view_gpdm.minimize.max_iterations = 20;
  o.lift.num_restarts = 1;
  o.lift.minimize.max_iterations = 30;
  return o;
}

TEST(ModelSetTraining, WarmStartedViewsRefineTheirNearestAnchorWhateverTheThreadCount) {
  const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  Motion walk = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk);
  walk.frames = walk.frames.topRows(160).eval();
  const std::vector<TrainingTrial> trials = {{"35_01", walk}};
  const ModelSetOptions cold = WarmStartTestOptions();
  const HierarchicalModelSet plain = TrainModelSet(trials, cold);

  // Every view an anchor: exactly the cold-started set.
  ModelSetOptions same = cold;
  same.view_anchor_step_deg = 30.0;
  const HierarchicalModelSet all_anchors = TrainModelSet(trials, same);
  for (size_t k = 0; k < plain.views.size(); ++k) {
    EXPECT_EQ(all_anchors.views[k].gpdm.latent(), plain.views[k].gpdm.latent()) << k;
    EXPECT_EQ(all_anchors.views[k].lift.alpha(), plain.views[k].lift.alpha()) << k;
  }

  // Anchors every 90 degrees: views at 0, 90, 180, 270 are the cold models;
  // the others start at their anchor and stop within the refine budget, with
  // an objective no worse than where they started.
  ModelSetOptions warm = cold;
  warm.view_anchor_step_deg = 90.0;
  warm.view_refine_iterations = 5;
  warm.max_threads = 1;
  const HierarchicalModelSet one = TrainModelSet(trials, warm);
  const ViewGrid grid(cold.grid);
  for (int v = 0; v < grid.Size(); ++v) {
    const double theta = grid.View(v).theta_deg;
    const GpdmTrainingSummary& t = one.views[v].gpdm.training();
    if (std::fmod(theta, 90.0) == 0.0) {
      EXPECT_EQ(one.views[v].gpdm.latent(), plain.views[v].gpdm.latent()) << theta;
    } else {
      EXPECT_LE(t.iterations, 5) << theta;
      EXPECT_LE(t.objective, t.initial_objective) << theta;
      EXPECT_NE(one.views[v].gpdm.latent(), plain.views[v].gpdm.latent()) << theta;
    }
  }
  warm.max_threads = 2;
  const HierarchicalModelSet two = TrainModelSet(trials, warm);
  for (size_t k = 0; k < one.views.size(); ++k) {
    EXPECT_EQ(two.views[k].gpdm.latent(), one.views[k].gpdm.latent()) << k;
    EXPECT_EQ(two.views[k].lift.alpha(), one.views[k].lift.alpha()) << k;
  }
}

TEST(ModelSetTraining, CheckpointSecondsSkipsChunksButNeverAMotionsLast) {
  const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
  Motion walk = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk);
  walk.frames = walk.frames.topRows(160).eval();
  ModelSetOptions o = WarmStartTestOptions();
  o.checkpoint_views = 2;  // 12 views: 6 chunks
  int calls = 0;
  const auto count = [&](const HierarchicalModelSet&) { ++calls; };
  const HierarchicalModelSet every = TrainModelSet({{"35_01", walk}}, o, {}, count);
  EXPECT_EQ(calls, 6);
  o.checkpoint_seconds = 1e9;
  calls = 0;
  int last_trained = 0;
  const HierarchicalModelSet rare = TrainModelSet({{"35_01", walk}}, o, {}, [&](const HierarchicalModelSet& p) {
    ++calls;
    last_trained = p.NumTrainedViews();
  });
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(last_trained, 12);  // the end is saved
  for (size_t k = 0; k < every.views.size(); ++k)
    EXPECT_EQ(rare.views[k].gpdm.latent(), every.views[k].gpdm.latent()) << k;
  o.checkpoint_seconds = -1.0;
  std::string error;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("checkpoint_seconds"), std::string::npos) << error;
}

TEST(ModelSetTraining, BadWarmStartOptionsAreNamed) {
  ModelSetOptions o = WarmStartTestOptions();
  std::string error;
  o.view_anchor_step_deg = 7.0;  // does not divide 360
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("view_anchor_step_deg"), std::string::npos) << error;
  o.view_anchor_step_deg = 90.0;
  o.view_refine_iterations = 0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("view_refine_iterations"), std::string::npos) << error;
  o.view_anchor_step_deg = -1.0;
  EXPECT_FALSE(o.Check(&error));
}

// docs/design.md 4.1: no view given. A static camera 5 m away (focal 1000 px)
// sees the training walk; the filter starts from the grid search, keeps the
// mirror views alive and lets the motion cue choose.
TrackerOptions AutoViewOptionsForTest() {
  TrackerOptions o;
  o.num_particles = 200;
  o.seed = 5;
  o.auto_view.enabled = true;
  o.motion_cue.enabled = true;
  o.focal_px = 1000.0;
  return o;
}

// A ring of 24 views (15 deg) at phi = 0, trained once for the automatic-start
// tests: on the 30 deg ring of the fixture the views between two models
// (45, 135, ...) fit the points worse than a wrong view at another gait phase.
const HierarchicalModelSet& FineRing() {
  static const HierarchicalModelSet set = [] {
    const Skeleton sk = ReadAsf(testing::DataPath("mocap/cmu/35.asf"));
    const Motion walk = ReadAmc(testing::DataPath("mocap/cmu/35_01.amc"), sk);
    ModelSetOptions o;
    o.grid.theta_step_deg = 15.0;
    o.grid.phi_min_deg = o.grid.phi_max_deg = 0.0;
    o.full_gpdm.minimize.max_iterations = 80;
    o.view_gpdm.minimize.max_iterations = 40;
    o.lift.num_restarts = 1;
    o.lift.minimize.max_iterations = 80;
    return TrainModelSet({{"35_01", walk}}, o);
  }();
  return set;
}

SyntheticClip StaticCameraClip(const Motion& motion, double theta, int count) {
  SyntheticOptions so;
  so.camera = SyntheticCameraKind::kStaticCamera;
  so.view = {theta, 0.0};
  so.noise_px = 1.0;
  return MakeSyntheticClip(motion, 0, count, so);
}

TEST_F(TrackerTest, GridSearchScoresTheTrueViewBest) {
  // A training frame seen exactly from a grid view fits it with zero residual.
  const SyntheticClip clip = Clip(120.0, 10, 1);
  const ViewSearchResult r = SearchGridViews(*models_, clip.observations.frames[0], true, LikelihoodOptions{},
                                             AutoViewOptions{}, 1);
  const int truth = models_->grid().Nearest({120.0, 0.0});
  EXPECT_NEAR(r.log_score[truth], 0.0, 1e-6);
  EXPECT_NEAR(r.best_frame[truth], 10, 0);
  EXPECT_NEAR(r.best_scale[truth], 200.0, 1e-6);
  for (double s : r.log_score) EXPECT_LE(s, r.log_score[truth] + 1e-9);
  EXPECT_DOUBLE_EQ(r.cdf.back(), 1.0);
}

TEST_F(TrackerTest, AutomaticStartFindsTheViewAtEightAzimuths) {
  // Bounds on the mean error of the last 10 frames in which the pelvis is
  // seen (the static camera at 5 m sees the crossing walkers leave its image
  // from frame 40 or so), the goals of 10 and 20 deg (docs/design.md:
  // Finding the view without a prior) plus a margin: 12 deg from the sides
  // and obliques, 25 deg front and back. Measured at seed 5: 1.0 to 4.2 deg
  // over the eight views (0.9 to 5.3 with the pelvis taken on the axis).
  for (double theta = 0.0; theta < 360.0; theta += 45.0) {
    const SyntheticClip clip = StaticCameraClip(*motion_, theta, 60);
    // The camera's principal point, as the video pipeline gives it (ForImageSize).
    TrackerOptions o = AutoViewOptionsForTest();
    o.principal_point_px = clip.camera.PrincipalPoint();
    const TrackingRun run = RunTracker(FineRing(), clip, TrackerKind::kHierarchical, o);
    int end = 60;
    while (end > 10 && !clip.observations.frames[end - 1].visible[kPelvisIndex]) --end;
    ASSERT_GE(end, 30) << "theta " << theta << ": the walker leaves the image too soon";
    double last = 0.0;
    for (int i = end - 10; i < end; ++i) last += ViewDistanceDeg(run.estimates[i].view, clip.true_views[i]) / 10.0;
    std::printf("theta %5.1f: mean view error of the last 10 frames seen (to frame %d) %.1f deg\n", theta, end, last);
    const bool front_or_back = theta == 0.0 || theta == 180.0;
    EXPECT_LT(last, front_or_back ? 25.0 : 12.0) << "theta " << theta << ": the view at the end "
                                                  << run.estimates[end - 1].view.theta_deg << ", true "
                                                  << clip.true_views[end - 1].theta_deg;
    ASSERT_FALSE(run.estimates.back().view_modes.empty());
    EXPECT_NEAR(run.estimates.back().view.theta_deg, run.estimates.back().view_modes[0].view.theta_deg, 1e-12);
  }
}

TEST_F(TrackerTest, AWalkerFarOffTheAxisIsComparedAlongItsRay) {
  // docs/design.md: The camera along the ray. A wide camera (focal 400 px,
  // 77 degrees across 640 px) 5 m from a walker at 45 degrees: over two
  // seconds the pelvis moves 25 degrees off the axis, where the real image
  // stretches the body sideways. In the virtual camera along the ray the
  // points are the view models' weak perspective again.
  SyntheticOptions so;
  so.camera = SyntheticCameraKind::kStaticCamera;
  so.view = {45.0, 0.0};
  so.focal_px = 400.0;
  so.noise_px = 0.5;
  const SyntheticClip clip = MakeSyntheticClip(*motion_, 0, 60, so);
  double mean_error[2] = {0.0, 0.0};
  double off_axis_deg = 0.0;
  for (int rectify = 0; rectify < 2; ++rectify) {
    TrackerOptions o;
    o.num_particles = 200;
    o.initial_view = so.view;
    o.focal_px = so.focal_px;
    o.principal_point_px = clip.camera.PrincipalPoint();
    o.rectify_to_ray = rectify == 1;
    const TrackingRun run = RunTracker(FineRing(), clip, TrackerKind::kHierarchical, o);
    int seen = 0;
    for (int i = 30; i < 60; ++i) {
      if (!clip.observations.frames[i].visible[kPelvisIndex]) continue;
      mean_error[rectify] += ViewDistanceDeg(run.estimates[i].view, clip.true_views[i]);
      ++seen;
      const Vec2 off = (clip.observations.frames[i].points_px[kPelvisIndex] - clip.camera.PrincipalPoint()) / so.focal_px;
      off_axis_deg = std::max(off_axis_deg, std::atan(off.norm()) * 180.0 / M_PI);
    }
    ASSERT_GE(seen, 20);
    mean_error[rectify] /= seen;
  }
  std::printf("pelvis up to %.0f deg off the axis: mean view error of frames 30-59 %.1f deg along the ray, %.1f in "
              "the image\n", off_axis_deg, mean_error[1], mean_error[0]);
  // Measured: 2.6 deg along the ray, 13.3 in the image.
  EXPECT_GT(off_axis_deg, 20.0);
  EXPECT_LT(mean_error[1], 6.0);
  EXPECT_LT(mean_error[1], 0.5 * mean_error[0]);
}

TEST_F(TrackerTest, AFreePelvisIsReportedWhereTheFitPutsIt) {
  // docs/design.md: The fitted pelvis. A detector's pelvis 30 px off the
  // body (a hollow shirt, a bag) is one more shape point under a free
  // translation: the estimate's pelvis is where the other points put it,
  // far nearer the truth than the detection.
  const SyntheticClip clip = Clip(90.0, 0, 30);
  SyntheticClip biased = clip;
  const Vec2 bias(24.0, -18.0);
  for (FrameObservation& f : biased.observations.frames) f.points_px[kPelvisIndex] += bias;
  TrackerOptions o;
  o.num_particles = 200;
  o.initial_view = {90.0, 0.0};
  o.pelvis_anchor = false;
  const TrackingRun run = RunTracker(*models_, biased, TrackerKind::kHierarchical, o);
  double error = 0.0;
  for (int i = 10; i < 30; ++i) {
    ASSERT_TRUE(run.estimates[i].pelvis_px.has_value()) << i;
    error += (*run.estimates[i].pelvis_px - clip.observations.frames[i].points_px[kPelvisIndex]).norm() / 20.0;
  }
  std::printf("a pelvis detected %.0f px off: the estimate's pelvis is %.1f px from the truth\n", bias.norm(), error);
  EXPECT_LT(error, 0.3 * bias.norm());
  // Anchored (eq. 23 as the paper writes it), the pelvis is the observed one.
  o.pelvis_anchor = true;
  const TrackingRun anchored = RunTracker(*models_, biased, TrackerKind::kHierarchical, o);
  EXPECT_LT((*anchored.estimates[20].pelvis_px - biased.observations.frames[20].points_px[kPelvisIndex]).norm(), 1e-9);
}

TEST_F(TrackerTest, ASigmaInBodyHeightsGivesTheSameEstimateAtAThirdOfTheResolution) {
  // docs/design.md: Sigma in body heights. The same camera at a third of the
  // resolution: every point, the focal length and the principal point times
  // 1/3. The automatic start, the motion cue and the camera along the ray
  // are all on. With eq. 23's sigma a fraction of the observed height the
  // run is the same run: the view to rounding, S a third. With a sigma in
  // pixels the small picture is tracked differently.
  const SyntheticClip clip = StaticCameraClip(*motion_, 60.0, 30);
  const double k = 1.0 / 3.0;
  SyntheticClip small = clip;
  for (FrameObservation& f : small.observations.frames)
    for (Vec2& p : f.points_px) p *= k;
  TrackerOptions o = AutoViewOptionsForTest();
  o.principal_point_px = clip.camera.PrincipalPoint();
  o.sigma_height_fraction = 0.03;
  o.sigma_floor_px = 0.5;  // below every frame's sigma at both sizes
  TrackerOptions os = o;
  os.focal_px *= k;
  os.principal_point_px = *o.principal_point_px * k;
  os.default_scale_px_per_m *= k;
  const TrackingRun big = RunTracker(FineRing(), clip, TrackerKind::kHierarchical, o);
  const TrackingRun third = RunTracker(FineRing(), small, TrackerKind::kHierarchical, os);
  ASSERT_EQ(big.estimates.size(), third.estimates.size());
  double worst_view = 0.0, worst_scale = 0.0;
  for (size_t i = 0; i < big.estimates.size(); ++i) {
    worst_view = std::max(worst_view, ViewDistanceDeg(big.estimates[i].view, third.estimates[i].view));
    worst_scale = std::max(worst_scale,
                           std::abs(third.estimates[i].scale_px_per_m / big.estimates[i].scale_px_per_m - k) / k);
  }
  EXPECT_LT(worst_view, 1e-6);
  EXPECT_LT(worst_scale, 1e-9);
  // The same pair with sigma 6 px at both sizes.
  o.sigma_height_fraction = os.sigma_height_fraction = 0.0;
  const TrackingRun big_px = RunTracker(FineRing(), clip, TrackerKind::kHierarchical, o);
  const TrackingRun third_px = RunTracker(FineRing(), small, TrackerKind::kHierarchical, os);
  double differs = 0.0;
  for (size_t i = 0; i < big_px.estimates.size(); ++i)
    differs = std::max(differs, ViewDistanceDeg(big_px.estimates[i].view, third_px.estimates[i].view));
  std::printf("a third of the resolution: views agree to %.2g deg with sigma in heights, differ by up to %.1f deg "
              "with sigma in pixels\n", worst_view, differs);
  EXPECT_GT(differs, 1.0);
}

TEST(ObservedBodyHeight, IsHeadToTheFartherFootTip) {
  FrameObservation obs;
  EXPECT_FALSE(ObservedBodyHeightPx(obs).has_value());
  obs.visible[kHeadIndex] = true;
  obs.points_px[kHeadIndex] = Vec2(100.0, 50.0);
  EXPECT_FALSE(ObservedBodyHeightPx(obs).has_value());  // no foot
  obs.visible[kLeftFootIndex] = true;
  obs.points_px[kLeftFootIndex] = Vec2(103.0, 54.0);
  EXPECT_DOUBLE_EQ(*ObservedBodyHeightPx(obs), 5.0);
  obs.visible[kRightFootIndex] = true;
  obs.points_px[kRightFootIndex] = Vec2(88.0, 85.0);  // 12, 35: 37 px
  EXPECT_DOUBLE_EQ(*ObservedBodyHeightPx(obs), 37.0);
  obs.visible[kHeadIndex] = false;
  EXPECT_FALSE(ObservedBodyHeightPx(obs).has_value());
}

TEST_F(TrackerTest, MotionCueTellsLeftWalkingFromRightWalkingSideViews) {
  // From theta = 90 the walker crosses to the image left, from 270 to the
  // right; with the cue both are found, and its log factor at the end favours
  // the true side over its mirror.
  for (double theta : {90.0, 270.0}) {
    const SyntheticClip clip = StaticCameraClip(*motion_, theta, 60);
    const TrackingRun run = RunTracker(FineRing(), clip, TrackerKind::kHierarchical, AutoViewOptionsForTest());
    const ViewAngles end = run.estimates.back().view;
    EXPECT_LT(ViewDistanceDeg(end, clip.true_views.back()), 30.0) << "theta " << theta << ": " << end.theta_deg;
    EXPECT_GT(ViewDistanceDeg(end, LeftRightMirror(clip.true_views.back())), 90.0) << "theta " << theta;
  }
}

TEST_F(TrackerTest, AutomaticStartIsTheSameFor1_2And8Threads) {
  const SyntheticClip clip = StaticCameraClip(*motion_, 135.0, 20);
  std::vector<std::vector<PoseEstimate>> runs;
  for (int threads : {1, 2, 8}) {
    TrackerOptions o = AutoViewOptionsForTest();
    o.max_threads = threads;
    runs.push_back(RunTracker(FineRing(), clip, TrackerKind::kHierarchical, o).estimates);
  }
  for (size_t r = 1; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (size_t i = 0; i < runs[0].size(); ++i) {
      EXPECT_EQ(runs[r][i].y_all, runs[0][i].y_all) << "frame " << i;
      EXPECT_EQ(runs[r][i].view.theta_deg, runs[0][i].view.theta_deg);
      ASSERT_EQ(runs[r][i].view_modes.size(), runs[0][i].view_modes.size());
      for (size_t m = 0; m < runs[0][i].view_modes.size(); ++m)
        EXPECT_EQ(runs[r][i].view_modes[m].weight, runs[0][i].view_modes[m].weight);
    }
  }
}

// docs/design.md: The refined pose. The search starts at the lift and only
// moves to a lower energy, eq. 23's squared residuals plus the pull back to
// the lift, which is 0 there: so in every frame the refined pose's points fit
// at least as well as the lift's, and it lies within r sqrt(2 E(lift)) of
// the lift. The filter itself is untouched: the same views and scales.
TEST_F(TrackerTest, TheRefinedPoseFitsThePointsAtLeastAsWellAndStaysNearTheLift) {
  SyntheticOptions so;
  so.view = {60.0, 0.0};
  so.noise_px = 3.0;
  const SyntheticClip clip = MakeSyntheticClip(*motion_, 5, 30, so);
  TrackerOptions o;
  o.num_particles = 100;
  o.initial_view = {60.0, 0.0};
  const TrackingRun lifted = RunTracker(*models_, clip, TrackerKind::kHierarchical, o);
  o.pose_refine_radius = 2.0;
  const TrackingRun refined = RunTracker(*models_, clip, TrackerKind::kHierarchical, o);
  ASSERT_EQ(lifted.estimates.size(), refined.estimates.size());
  const auto residual = [&](const PoseEstimate& e, const FrameObservation& obs) {
    const Extremities2D pred = e.scale_px_per_m * ProjectionRows(e.view) * ReconstructExtremities(*models_, e.y_all);
    return EvaluateLikelihood(pred, obs, obs.points_px[kPelvisIndex], o.likelihood).sum_sq_px;
  };
  const double r = o.pose_refine_radius * models_->full_mean_step;
  int moved = 0;
  double sum_lifted = 0.0, sum_refined = 0.0;
  for (size_t f = 0; f < lifted.estimates.size(); ++f) {
    const PoseEstimate& a = lifted.estimates[f];
    const PoseEstimate& b = refined.estimates[f];
    const FrameObservation& obs = clip.observations.frames[f];
    EXPECT_EQ(a.view.theta_deg, b.view.theta_deg) << f;
    EXPECT_EQ(a.scale_px_per_m, b.scale_px_per_m) << f;
    const double ea = residual(a, obs), eb = residual(b, obs);
    EXPECT_LE(eb, ea + 1e-9 * (1.0 + ea)) << f;
    const double energy = ea / (2.0 * o.likelihood.sigma_px * o.likelihood.sigma_px);
    EXPECT_LE((b.x_all - a.x_all).norm(), r * std::sqrt(2.0 * energy) + 1e-12) << f;
    moved += (b.x_all - a.x_all).norm() > 0.0;
    sum_lifted += ea;
    sum_refined += eb;
  }
  // It does move, and the points fit better over the clip.
  EXPECT_GT(moved, 10);
  EXPECT_LT(sum_refined, 0.9 * sum_lifted);
  o.pose_refine_radius = -1.0;
  EXPECT_THROW(MakeTracker(TrackerKind::kHierarchical, *models_, o), OptionsError);
}

TEST_F(TrackerTest, OptionsAreChecked) {
  TrackerOptions o;
  o.num_particles = 0;
  EXPECT_THROW(MakeTracker(TrackerKind::kHierarchical, *models_, o), OptionsError);
  o.num_particles = 10;
  o.likelihood.sigma_px = -1;
  EXPECT_THROW(MakeTracker(TrackerKind::kBaseline, *models_, o), OptionsError);
  o.likelihood.sigma_px = 6.0;
  o.sigma_height_fraction = 0.6;
  EXPECT_THROW(MakeTracker(TrackerKind::kHierarchical, *models_, o), OptionsError);
  o.sigma_height_fraction = 0.05;
  o.sigma_floor_px = 0.0;
  EXPECT_THROW(MakeTracker(TrackerKind::kHierarchical, *models_, o), OptionsError);
}

}  // namespace
}  // namespace hgpt

namespace hgpt {
namespace {

// docs/design.md: The assumed field of view.
TEST(TrackerFocal, AGivenFocalWinsElseTheAssumedFieldOfViewGivesAClosedForm) {
  TrackerOptions o;
  o.assumed_fov_deg = 90.0;  // tan 45 = 1: half the width
  EXPECT_NEAR(EffectiveFocalPx(o, 640), 320.0, 1e-9);
  o.assumed_fov_deg = 60.0;  // (W / 2) / tan 30 = W * sqrt(3) / 2
  EXPECT_NEAR(EffectiveFocalPx(o, 768), 768.0 * std::sqrt(3.0) / 2.0, 1e-9);
  const TrackerOptions sized = ForImageSize(o, 768, 432);
  EXPECT_NEAR(sized.focal_px, 768.0 * std::sqrt(3.0) / 2.0, 1e-9);
  ASSERT_TRUE(sized.principal_point_px.has_value());  // the image centre
  EXPECT_EQ(*sized.principal_point_px, Vec2(383.5, 215.5));
  TrackerOptions given = o;
  given.principal_point_px = Vec2(400.0, 200.0);  // a given one is kept
  EXPECT_EQ(*ForImageSize(given, 768, 432).principal_point_px, Vec2(400.0, 200.0));
  EXPECT_FALSE(ForImageSize(o, 0, 0).principal_point_px.has_value());
  EXPECT_EQ(EffectiveFocalPx(o, 0), 0.0);  // no width known: no focal
  o.focal_px = 579.4;
  EXPECT_EQ(EffectiveFocalPx(o, 768), 579.4);
  o.focal_px = 0.0;
  o.assumed_fov_deg = 0.0;
  EXPECT_EQ(EffectiveFocalPx(o, 768), 0.0);
  std::string error;
  EXPECT_TRUE(o.Check(&error)) << error;
  o.assumed_fov_deg = 171.0;
  EXPECT_FALSE(o.Check(&error));
  EXPECT_NE(error.find("assumed_fov_deg"), std::string::npos) << error;
  o.assumed_fov_deg = -1.0;
  EXPECT_FALSE(o.Check(&error));
}

}  // namespace
}  // namespace hgpt
