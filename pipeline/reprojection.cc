#include "pipeline/reprojection.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

#include "core/geometry/view_sphere.h"

namespace hgpt::pipeline {

std::optional<Vec2> PelvisAnchorPx(const vision::Detection& detection) {
  const FrameObservation& obs = detection.observation;
  if (obs.visible[kPelvisIndex]) return obs.points_px[kPelvisIndex];
  const vision::DetectionStatus s = detection.report.status;
  if (s == vision::DetectionStatus::kOk || s == vision::DetectionStatus::kSeveralBlobs)
    return Vec2(detection.report.centroid_px.x, detection.report.centroid_px.y);
  return std::nullopt;
}

ReprojectedBones ReprojectPose(const SkeletonPose& pose, const ViewAngles& view, double scale_px_per_m,
                               const Vec2& pelvis_px) {
  ReprojectedBones bones;
  if (pose.position_m.empty()) return bones;
  const Vec3& pelvis = pose.position_m[0];
  bones.start_px.reserve(pose.position_m.size());
  bones.tip_px.reserve(pose.tip_m.size());
  for (const Vec3& q : pose.position_m)
    bones.start_px.push_back(pelvis_px + ProjectWeakPerspective(view, scale_px_per_m, q, pelvis));
  for (const Vec3& q : pose.tip_m) bones.tip_px.push_back(pelvis_px + ProjectWeakPerspective(view, scale_px_per_m, q, pelvis));
  return bones;
}

void DrawReprojectedBones(const ReprojectedBones& bones, cv::Mat* image) {
  if (image == nullptr || image->empty() || image->type() != CV_8UC3)
    throw std::invalid_argument("DrawReprojectedBones: expected a non-empty CV_8UC3 image");
  auto px = [](const Vec2& u) {
    return cv::Point(static_cast<int>(std::lround(u.x())), static_cast<int>(std::lround(u.y())));
  };
  for (size_t j = 0; j < bones.start_px.size() && j < bones.tip_px.size(); ++j)
    cv::line(*image, px(bones.start_px[j]), px(bones.tip_px[j]), cv::Scalar(40, 220, 40), 2, cv::LINE_AA);
}

bool DrawEstimate(const vision::Detection& detection, const PoseEstimate& estimate, const SkeletonPose& pose,
                  cv::Mat* image) {
  if (!estimate.started || !(estimate.scale_px_per_m > 0.0)) return false;
  const std::optional<Vec2> anchor = PelvisAnchorPx(detection);
  if (!anchor) return false;
  DrawReprojectedBones(ReprojectPose(pose, estimate.view, estimate.scale_px_per_m, *anchor), image);
  return true;
}

}  // namespace hgpt::pipeline
