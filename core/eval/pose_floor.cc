#include "core/eval/pose_floor.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/eval/metrics.h"
#include "core/eval/tracking_eval.h"
#include "core/mocap/features.h"

namespace hgpt {

std::vector<double> PoseFloorErrorsM(const HierarchicalModelSet& models, const Skeleton& output_skeleton,
                                     const Motion& test_motion, int first_frame, int num_frames) {
  if (first_frame < 0 || num_frames < 0 || first_frame + num_frames > test_motion.NumFrames())
    throw std::invalid_argument("PoseFloorErrorsM: frames [" + std::to_string(first_frame) + ", " +
                                std::to_string(first_frame + num_frames) + ") exceed the test motion's " +
                                std::to_string(test_motion.NumFrames()));
  if (output_skeleton.NumJoints() != test_motion.skeleton.NumJoints())
    throw std::invalid_argument("PoseFloorErrorsM: skeletons differ in joint count");
  std::vector<Eigen::Matrix3Xd> training;
  for (int m = 0; m < models.NumMotions(); ++m) {
    const HierarchicalModelSet& set = models.MotionModels(m);
    for (int k = 0; k < set.NumFrames(); ++k)
      training.push_back(JointTipsRelativeToPelvis(output_skeleton, set.layout, set.y_all.row(k).transpose()));
  }
  if (training.empty()) throw std::invalid_argument("PoseFloorErrorsM: the model set has no training frames");
  const FeatureSet truth_layout = ExtractFeatures(test_motion);
  std::vector<double> out;
  for (int i = first_frame; i < first_frame + num_frames; ++i) {
    const Eigen::Matrix3Xd t = JointTipsRelativeToPelvis(test_motion.skeleton, truth_layout, truth_layout.y_all.row(i).transpose());
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Matrix3Xd& e : training) best = std::min(best, MeanPointErrorM(e, t));
    out.push_back(best);
  }
  return out;
}

}  // namespace hgpt
