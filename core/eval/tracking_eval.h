#pragma once
// The tracking experiments (docs/method.md 5: E2, E3, E4 and beyond the paper):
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
  bool Check(std::string* error) const;
};

struct TrackingRow {
  std::string scenario;
  std::string paper_reference;
  std::string tracker;               // "hierarchical" or "baseline"
  MeanSpread angle_rms_deg;          // RMS joint-angle error per trial (moving DOFs)
  MeanSpread view_error_deg;         // mean great-circle view error per trial
  MeanSpread position_error_m;       // mean joint-position error per trial (heading frame)
  int num_particles = 0;
  int num_frames = 0;
  double filter_fps = 0.0;           // frames per second of the filter alone
};

// Runs one scenario with each tracker kind. Progress: one event per trial.
std::vector<TrackingRow> RunTrackingScenario(const HierarchicalModelSet& models, const TrackingScenario& scenario,
                                             const std::vector<TrackerKind>& kinds,
                                             const ProgressCallback& progress = {});

// Estimates of one run (for tests and the CLI).
struct TrackingRun {
  std::vector<PoseEstimate> estimates;
  double angle_rms_deg = 0.0;
  double view_error_deg = 0.0;
  double position_error_m = 0.0;
  double seconds = 0.0;
};
TrackingRun RunTracker(const HierarchicalModelSet& models, const SyntheticClip& clip, TrackerKind kind,
                       const TrackerOptions& options);

}  // namespace hgpt
