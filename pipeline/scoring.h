#pragma once
// Scoring a tracked rendered clip against its truth: what the demo reports
// and the end-to-end tests bound (docs/design.md 5, "beyond the paper").

#include <vector>

#include "core/eval/metrics.h"
#include "core/mocap/skeleton.h"
#include "core/tracking/model_set.h"
#include "pipeline/render_trial.h"
#include "pipeline/track_output.h"

namespace hgpt::pipeline {

struct TruthScore {
  double angle_rms_deg = 0.0;  // joint-angle RMS over the moving DOFs
  double view_error_deg = 0.0; // mean great-circle error of the view
  DetectionError detection;    // the 2-D points against the renderer's projection
  double mpjpe_m = 0.0;        // joint tips, pelvis at the origin, heading frame
  double pa_mpjpe_m = 0.0;     // the same after Procrustes
  double mirror_mpjpe_m = 0.0; // per frame the better of the estimate and its left/right mirror
  MotionLabelScore labels;     // with true motion labels
  int frames = 0;
};

// `frames[i]` is the estimate of the rendered frame truth.frames[i];
// `motion` is the rendered (subsampled) motion, every `step`-th frame of the
// source. Throws std::invalid_argument when the counts differ.
// `true_motion`, when not empty, is the motion index of each rendered frame
// (scored after settle_frames, see ScoreMotionLabels).
TruthScore ScoreAgainstTruth(const std::vector<TrackOutputFrame>& frames, const TrialTruth& truth,
                             const Motion& motion, int step, const HierarchicalModelSet& models,
                             const std::vector<int>& true_motion = {}, int settle_frames = 15);

}  // namespace hgpt::pipeline
