#pragma once
// The tracking experiments (docs/design.md 5: E2, E3, E4 and beyond the paper):
// synthetic observations of a test clip, both trackers, several trials, and
// the error against the truth.

#include <string>
#include <vector>

#include "core/common/progress.h"
#include "core/eval/metrics.h"
#include "core/eval/synthetic.h"
#include "core/tracking/tracker.h"

namespace hgpt {

struct TrackingScenario {
  std::string name;                 // row label, e.g. "E3 theta=pi"
  std::string paper_reference;      // what the paper reports, for the table ("9.9 deg")
  const Motion* test_motion = nullptr;  // at the tracking frame rate
  std::string test_name;            // its label
  int first_frame = 0;              // the clip
  int num_frames = 60;
  SyntheticOptions observations;    // camera, noise, drops
  TrackerOptions tracker;           // particles, noise levels, view prior
  int trials = 5;                   // independent runs (seeds seed .. seed + trials - 1)
  // The true motion of each test_motion frame (an index into the model set's
  // motions; -1 unknown); empty: the labels are not scored.
  std::vector<int> true_motion;
  // Frames after a change of the true motion before its label is scored as
  // settled (MotionLabelScore::settled_accuracy).
  int settle_frames = 15;
  bool Check(std::string* error) const;
};

struct TrackingRow {
  std::string scenario;
  std::string paper_reference;
  std::string tracker;               // "hierarchical" or "baseline"
  MeanSpread angle_rms_deg;          // RMS joint-angle error per trial (moving DOFs)
  MeanSpread view_error_deg;         // mean great-circle view error per trial
  MeanSpread position_error_m;       // MPJPE per trial: pelvis at the origin, heading frame, metres
  MeanSpread pa_position_error_m;    // PA-MPJPE per trial (after Procrustes), metres
  // MPJPE forgiving the left/right mirror per frame (MirrorAwarePointErrorM):
  // what is left when the ambiguity of a side view is not counted.
  MeanSpread mirror_position_error_m;
  // False when the test motion is on another skeleton than the model set
  // (another subject): angle_rms_deg is then not comparable and not given.
  bool angles_comparable = true;
  // With TrackingScenario::true_motion: the label scores per trial.
  bool labels_scored = false;
  MeanSpread label_accuracy;
  MeanSpread settled_label_accuracy;
  MeanSpread frames_to_switch;
  int num_particles = 0;
  int num_frames = 0;
  double filter_fps = 0.0;           // frames per second of the filter alone
  // The row's pose floor (PoseFloorErrorsM), mean over its frames, metres:
  // the MPJPE of the best training pose; the same for every tracker.
  double pose_floor_m = 0.0;
};

// Runs one scenario with each tracker kind. Progress: one event per trial.
std::vector<TrackingRow> RunTrackingScenario(const HierarchicalModelSet& models, const TrackingScenario& scenario,
                                             const std::vector<TrackerKind>& kinds,
                                             const ProgressCallback& progress = {});

// What the table of the paper's tracking experiments is built from.
struct TrackingTableInputs {
  const HierarchicalModelSet* models = nullptr;     // the view-sphere set
  const HierarchicalModelSet* e2_models = nullptr;  // one view model at (e2_theta_deg, 0) (paper 4.2)
  const Motion* train_motion = nullptr;             // the training trial, at the tracking rate
  std::string train_name;
  const Motion* held_trial = nullptr;               // another trial of the training subject (35_02)
  std::string held_trial_name = "35_02";
  const Motion* held_subject = nullptr;             // a trial of another subject (07_01)
  std::string held_subject_name = "07_01";
  int frames = 60;                                  // frames per test clip
  double e2_theta_deg = 90.0;
  int trials_e2 = 5;
  int trials_e3 = 10;
  int trials_other = 5;                             // E4 and the rows beyond the paper
  TrackerOptions tracker;                           // particles and noise levels of every row
};

// One row group of the table: a scenario and the model set it runs on.
struct TrackingTableEntry {
  const HierarchicalModelSet* models = nullptr;
  TrackingScenario scenario;
};

// E4's scene (docs/design.md 5): a static camera 4 m away at view (60, 10),
// focal 800 px, the walker turning 20 degrees/s; the tracker's prior and
// focal follow it. Sets those fields of *s and leaves the rest.
void SetE4Scene(TrackingScenario* s);

// The rows of `hgptrack eval tracking` (docs/design.md 5): E2 (one known
// view), E3 (theta = 180, phi = 0), E4 (static camera, turning walker), then
// the held-out trial and subject, dropped points, pixel noise and E4 on the
// held-out trial.
std::vector<TrackingTableEntry> PaperTrackingTable(const TrackingTableInputs& in);

// Estimates of one run (for tests and the CLI).
struct TrackingRun {
  std::vector<PoseEstimate> estimates;
  double angle_rms_deg = 0.0;
  double view_error_deg = 0.0;
  double position_error_m = 0.0;     // MPJPE, metres
  double pa_position_error_m = 0.0;  // PA-MPJPE, metres
  double mirror_position_error_m = 0.0;  // mirror-aware MPJPE, metres
  bool angles_comparable = true;     // same skeleton as the model set
  double seconds = 0.0;
};
// The estimate's joint positions are on models.skeleton: to score on the
// test subject's bone lengths, track with a set that carries them
// (WithBoneLengthsOf), as `track --skeleton` does.
TrackingRun RunTracker(const HierarchicalModelSet& models, const SyntheticClip& clip, TrackerKind kind,
                       const TrackerOptions& options);

// Every joint's bone tip relative to the pelvis in the heading frame (3 x
// joints) for a y_all row in `layout`: what MPJPE compares.
Eigen::Matrix3Xd JointTipsRelativeToPelvis(const Skeleton& skeleton, const FeatureSet& layout, const VecX& y_all);

}  // namespace hgpt
