#include "pipeline/scoring.h"

#include <stdexcept>
#include <string>

#include "core/eval/tracking_eval.h"
#include "core/mocap/features.h"

namespace hgpt::pipeline {

TruthScore ScoreAgainstTruth(const std::vector<TrackOutputFrame>& frames, const TrialTruth& truth,
                             const Motion& motion, int step, const HierarchicalModelSet& models,
                             const std::vector<int>& true_motion, int settle_frames) {
  if (frames.size() != truth.frames.size())
    throw std::invalid_argument("ScoreAgainstTruth: " + std::to_string(frames.size()) + " estimates for " +
                                std::to_string(truth.frames.size()) + " rendered frames");
  const FeatureSet truth_features = ExtractFeatures(motion);
  const int n = static_cast<int>(frames.size());
  MatX est(n, models.y_all.cols()), ref(n, models.y_all.cols());
  std::vector<ViewAngles> est_views, true_views;
  TruthScore score;
  const ObservationSequence truth_points = ToObservations(truth);
  if (!true_motion.empty() && static_cast<int>(true_motion.size()) != n)
    throw std::invalid_argument("ScoreAgainstTruth: " + std::to_string(true_motion.size()) + " motion labels for " +
                                std::to_string(n) + " frames");
  std::vector<int> est_motion;
  const std::vector<int> twin = LeftRightTwins(motion.skeleton);
  for (int i = 0; i < n; ++i) {
    est.row(i) = frames[i].estimate.y_all.transpose();
    ref.row(i) = truth_features.y_all.row(truth.frames[i].source_frame / step).transpose();
    const Eigen::Matrix3Xd e = JointTipsRelativeToPelvis(models.skeleton, models.layout, est.row(i).transpose());
    const Eigen::Matrix3Xd t = JointTipsRelativeToPelvis(motion.skeleton, truth_features, ref.row(i).transpose());
    score.mpjpe_m += MeanPointErrorM(e, t) / n;
    score.pa_mpjpe_m += ProcrustesPointErrorM(e, t) / n;
    score.mirror_mpjpe_m += MirrorAwarePointErrorM(e, t, twin) / n;
    est_motion.push_back(frames[i].estimate.motion);
    est_views.push_back(frames[i].estimate.view);
    true_views.push_back(truth.frames[i].view);
    AccumulateDetectionError(frames[i].observation, truth_points.frames[i], &score.detection);
  }
  score.angle_rms_deg = RmsAngleErrorDeg(est, ref, MovingColumns(models.y_all));
  score.view_error_deg = MeanViewErrorDeg(est_views, true_views);
  if (!true_motion.empty()) score.labels = ScoreMotionLabels(est_motion, true_motion, settle_frames);
  score.frames = n;
  return score;
}

}  // namespace hgpt::pipeline
