#include "pipeline/scoring.h"

#include <stdexcept>
#include <string>

#include "core/mocap/features.h"

namespace hgpt::pipeline {

TruthScore ScoreAgainstTruth(const std::vector<TrackOutputFrame>& frames, const TrialTruth& truth,
                             const Motion& motion, int step, const HierarchicalModelSet& models) {
  if (frames.size() != truth.frames.size())
    throw std::invalid_argument("ScoreAgainstTruth: " + std::to_string(frames.size()) + " estimates for " +
                                std::to_string(truth.frames.size()) + " rendered frames");
  const FeatureSet truth_features = ExtractFeatures(motion);
  const int n = static_cast<int>(frames.size());
  MatX est(n, models.y_all.cols()), ref(n, models.y_all.cols());
  std::vector<ViewAngles> est_views, true_views;
  TruthScore score;
  const ObservationSequence truth_points = ToObservations(truth);
  for (int i = 0; i < n; ++i) {
    est.row(i) = frames[i].estimate.y_all.transpose();
    ref.row(i) = truth_features.y_all.row(truth.frames[i].source_frame / step).transpose();
    est_views.push_back(frames[i].estimate.view);
    true_views.push_back(truth.frames[i].view);
    AccumulateDetectionError(frames[i].observation, truth_points.frames[i], &score.detection);
  }
  score.angle_rms_deg = RmsAngleErrorDeg(est, ref, MovingColumns(models.y_all));
  score.view_error_deg = MeanViewErrorDeg(est_views, true_views);
  score.frames = n;
  return score;
}

}  // namespace hgpt::pipeline
