#include "core/eval/tracking_eval.h"
#include "core/common/check_option.h"

#include <chrono>
#include <stdexcept>

#include "core/common/error.h"
#include "core/eval/pose_floor.h"
#include "core/geometry/pinhole.h"
#include "core/mocap/extremities.h"

namespace hgpt {

bool TrackingScenario::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (test_motion == nullptr) return fail("test_motion must be set");
  if (num_frames <= 0) return fail("num_frames must be > 0 (got " + std::to_string(num_frames) + ")");
  if (first_frame < 0 || first_frame + num_frames > test_motion->NumFrames())
    return fail("frames [" + std::to_string(first_frame) + ", " + std::to_string(first_frame + num_frames) +
                ") exceed the test motion's " + std::to_string(test_motion->NumFrames()));
  if (trials <= 0) return fail("trials must be > 0 (got " + std::to_string(trials) + ")");
  if (!true_motion.empty() && static_cast<int>(true_motion.size()) != test_motion->NumFrames())
    return fail("true_motion has " + std::to_string(true_motion.size()) + " labels for a test motion of " +
                std::to_string(test_motion->NumFrames()) + " frames");
  if (settle_frames < 0) return fail("settle_frames must be >= 0 (got " + std::to_string(settle_frames) + ")");
  std::string sub;
  if (!observations.Check(&sub)) return fail("observations." + sub);
  if (!tracker.Check(&sub)) return fail("tracker." + sub);
  return true;
}

Eigen::Matrix3Xd JointTipsRelativeToPelvis(const Skeleton& skeleton, const FeatureSet& layout, const VecX& y_all) {
  const SkeletonPose pose = skeleton.ForwardKinematics(HeadingFrameFromFeatures(skeleton, layout, y_all));
  Eigen::Matrix3Xd out(3, pose.tip_m.size());
  for (size_t j = 0; j < pose.tip_m.size(); ++j) out.col(j) = pose.tip_m[j] - pose.position_m[0];
  return out;
}

TrackingRun RunTracker(const HierarchicalModelSet& models, const SyntheticClip& clip, TrackerKind kind,
                       const TrackerOptions& options) {
  if (clip.y_all_truth.cols() != models.y_all.cols())
    throw std::invalid_argument("RunTracker: the test motion's features do not match the model set's layout");
  std::unique_ptr<Tracker> tracker = MakeTracker(kind, models, options);
  TrackingRun run;
  const auto t0 = std::chrono::steady_clock::now();
  for (const FrameObservation& obs : clip.observations.frames) run.estimates.push_back(tracker->Step(obs));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const int n = static_cast<int>(run.estimates.size());
  MatX est(n, models.y_all.cols());
  std::vector<ViewAngles> views;
  for (int i = 0; i < n; ++i) {
    est.row(i) = run.estimates[i].y_all.transpose();
    views.push_back(run.estimates[i].view);
  }
  run.angle_rms_deg = RmsAngleErrorDeg(est, clip.y_all_truth, MovingColumns(models.y_all));
  run.view_error_deg = MeanViewErrorDeg(views, clip.true_views);
  // Joint positions: the estimate on the model's skeleton, the truth on the
  // test motion's own (a different subject adds its bone-length difference).
  const FeatureSet truth_layout = ExtractFeatures(clip.motion);
  double pos = 0.0, pa = 0.0, mirror = 0.0;
  // The left/right twins of the test motion's joints: the MPJPE already pairs
  // the two skeletons' joints by index, so the estimate's have the same.
  const std::vector<int> twin = LeftRightTwins(clip.motion.skeleton);
  run.angles_comparable = SameSkeleton(models.skeleton, clip.motion.skeleton);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3Xd e = JointTipsRelativeToPelvis(models.skeleton, models.layout, est.row(i).transpose());
    const Eigen::Matrix3Xd t =
        JointTipsRelativeToPelvis(clip.motion.skeleton, truth_layout, clip.y_all_truth.row(i).transpose());
    if (e.cols() != t.cols()) throw std::invalid_argument("RunTracker: skeletons differ in joint count");
    pos += MeanPointErrorM(e, t);
    pa += ProcrustesPointErrorM(e, t);
    mirror += MirrorAwarePointErrorM(e, t, twin);
  }
  run.position_error_m = pos / n;
  run.pa_position_error_m = pa / n;
  run.mirror_position_error_m = mirror / n;
  return run;
}

std::vector<TrackingRow> RunTrackingScenario(const HierarchicalModelSet& models, const TrackingScenario& scenario,
                                             const std::vector<TrackerKind>& kinds,
                                             const ProgressCallback& progress) {
  ThrowIfInvalid(scenario);
  std::vector<TrackingRow> rows;
  double pose_floor_m = 0.0;
  for (double e : PoseFloorErrorsM(models, models.skeleton,
                                   *scenario.test_motion, scenario.first_frame, scenario.num_frames))
    pose_floor_m += e / scenario.num_frames;
  int done = 0;
  const int total = scenario.trials * static_cast<int>(kinds.size());
  for (TrackerKind kind : kinds) {
    std::vector<double> angle, view, position, pa_position, mirror_position;
    std::vector<double> label_accuracy, settled_accuracy, frames_to_switch;
    bool angles_comparable = true;
    double seconds = 0.0;
    for (int t = 0; t < scenario.trials; ++t) {
      SyntheticOptions so = scenario.observations;
      so.seed = scenario.observations.seed + static_cast<uint64_t>(t);
      const SyntheticClip clip = MakeSyntheticClip(*scenario.test_motion, scenario.first_frame, scenario.num_frames, so);
      TrackerOptions to = scenario.tracker;
      to.seed = scenario.tracker.seed + static_cast<uint64_t>(t);
      const TrackingRun run = RunTracker(models, clip, kind, to);
      angle.push_back(run.angle_rms_deg);
      view.push_back(run.view_error_deg);
      position.push_back(run.position_error_m);
      pa_position.push_back(run.pa_position_error_m);
      mirror_position.push_back(run.mirror_position_error_m);
      angles_comparable = angles_comparable && run.angles_comparable;
      if (!scenario.true_motion.empty()) {
        std::vector<int> estimate, truth;
        for (int i = 0; i < scenario.num_frames; ++i) {
          estimate.push_back(run.estimates[i].motion);
          truth.push_back(scenario.true_motion[scenario.first_frame + i]);
        }
        const MotionLabelScore ls = ScoreMotionLabels(estimate, truth, scenario.settle_frames);
        label_accuracy.push_back(ls.accuracy);
        settled_accuracy.push_back(ls.settled_accuracy);
        frames_to_switch.push_back(ls.mean_frames_to_switch);
      }
      seconds += run.seconds;
      ++done;
      if (progress) progress({scenario.name + " " + TrackerKindName(kind), done, total, run.angle_rms_deg, "rms_deg"});
    }
    TrackingRow row;
    row.scenario = scenario.name;
    row.paper_reference = scenario.paper_reference;
    row.tracker = TrackerKindName(kind);
    row.angle_rms_deg = Summarize(angle);
    row.view_error_deg = Summarize(view);
    row.position_error_m = Summarize(position);
    row.pa_position_error_m = Summarize(pa_position);
    row.mirror_position_error_m = Summarize(mirror_position);
    row.angles_comparable = angles_comparable;
    if (!scenario.true_motion.empty()) {
      row.labels_scored = true;
      row.label_accuracy = Summarize(label_accuracy);
      row.settled_label_accuracy = Summarize(settled_accuracy);
      row.frames_to_switch = Summarize(frames_to_switch);
    }
    row.num_particles = scenario.tracker.num_particles;
    row.num_frames = scenario.num_frames;
    row.filter_fps = seconds > 0 ? scenario.trials * scenario.num_frames / seconds : 0.0;
    row.pose_floor_m = pose_floor_m;
    rows.push_back(row);
  }
  return rows;
}

void SetE4Scene(TrackingScenario* s) {
  s->observations.camera = SyntheticCameraKind::kStaticCamera;
  s->observations.view = {60.0, 10.0};
  s->observations.distance_m = 4.0;
  s->observations.focal_px = 800.0;
  s->observations.turn_rate_deg_per_s = 20.0;
  s->observations.static_anchor = StaticAnchor::kPathMiddle;
  s->observations.frame_whole_path = true;
  s->tracker.initial_view = s->observations.view;
  s->tracker.focal_px = s->observations.focal_px;
  // The camera's principal point, as a video gives it (docs/design.md: The
  // pelvis off the optical axis): the static camera frames the whole path,
  // so the pelvis crosses its image well off the axis.
  s->tracker.principal_point_px = ImageCentrePx(s->observations.image_width, s->observations.image_height);
}

// The paper reference of rows beyond the paper.
const std::string kNoPaperFigure = "-";

std::vector<TrackingTableEntry> PaperTrackingTable(const TrackingTableInputs& in) {
  std::vector<TrackingTableEntry> table;
  TrackingScenario base;
  base.test_motion = in.train_motion;
  base.test_name = in.train_name;
  base.num_frames = in.frames;
  base.tracker = in.tracker;

  TrackingScenario e2 = base;  // one known virtual view, clip from the training motion
  e2.name = "E2 one view (train clip)";
  e2.paper_reference = "Fig.5: hierarchical < GPDM";
  e2.observations.view = {in.e2_theta_deg, 0.0};
  e2.tracker.fixed_view = true;
  e2.tracker.initial_view = e2.observations.view;
  e2.trials = in.trials_e2;
  table.push_back({in.e2_models, e2});

  TrackingScenario e3 = base;
  e3.name = "E3 theta=180 phi=0 (train)";
  e3.paper_reference = "9.9 deg";
  e3.observations.view = {180.0, 0.0};
  e3.tracker.initial_view = e3.observations.view;
  e3.trials = in.trials_e3;
  table.push_back({in.models, e3});

  TrackingScenario e4 = base;
  e4.name = "E4 static camera, turning walker";
  e4.paper_reference = "8.9 deg";
  SetE4Scene(&e4);
  e4.trials = in.trials_other;
  table.push_back({in.models, e4});

  // Beyond the paper.
  TrackingScenario s = e3;
  s.name = "held-out trial " + in.held_trial_name + " theta=180";
  s.paper_reference = kNoPaperFigure;
  s.test_motion = in.held_trial;
  s.trials = in.trials_other;
  table.push_back({in.models, s});
  s.name = "held-out subject " + in.held_subject_name + " theta=180";
  s.test_motion = in.held_subject;
  table.push_back({in.models, s});
  s = e3;
  s.paper_reference = kNoPaperFigure;
  s.name = in.held_trial_name + ", 20% points dropped";
  s.test_motion = in.held_trial;
  s.trials = in.trials_other;
  s.observations.drop_fraction = 0.2;
  table.push_back({in.models, s});
  s.name = in.held_trial_name + ", 2 px noise";
  s.observations.drop_fraction = 0.0;
  s.observations.noise_px = 2.0;
  table.push_back({in.models, s});
  s = e4;
  s.name = "E4 on held-out trial " + in.held_trial_name;
  s.paper_reference = kNoPaperFigure;
  s.test_motion = in.held_trial;
  table.push_back({in.models, s});
  return table;
}

}  // namespace hgpt
