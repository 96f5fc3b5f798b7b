#include "pipeline/reprojection.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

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

EstimateProjection::EstimateProjection(const ViewAngles& view, double scale_px_per_m, const Vec2& anchor_px,
                                       double ray_camera_focal_px,
                                       const std::optional<Vec2>& ray_camera_principal_point_px)
    : view_(view), scale_px_per_m_(scale_px_per_m), anchor_px_(anchor_px) {
  if (ray_camera_focal_px > 0.0 && ray_camera_principal_point_px) {
    camera_.emplace(ray_camera_focal_px, *ray_camera_principal_point_px, anchor_px, view.phi_deg);
    principal_point_px_ = *ray_camera_principal_point_px;
  }
}

bool EstimateProjection::Project(const Vec3& q, const Vec3& pelvis, Vec2* px) const {
  const Vec2 rel = ProjectWeakPerspective(view_, scale_px_per_m_, q, pelvis);
  if (!camera_) {
    *px = anchor_px_ + rel;
    return true;
  }
  // The anchor is on the virtual camera's axis, at its principal point.
  return camera_->FromVirtual(principal_point_px_ + rel, px);
}

std::optional<Vec2> EstimateAnchorPx(const vision::Detection& detection, const PoseEstimate& estimate) {
  if (estimate.pelvis_px) return estimate.pelvis_px;
  return PelvisAnchorPx(detection);
}

ReprojectedBones ReprojectPose(const SkeletonPose& pose, const EstimateProjection& projection) {
  ReprojectedBones bones;
  if (pose.position_m.empty()) return bones;
  const Vec3& pelvis = pose.position_m[0];
  bones.start_px.reserve(pose.position_m.size());
  bones.tip_px.reserve(pose.tip_m.size());
  for (size_t j = 0; j < pose.position_m.size() && j < pose.tip_m.size(); ++j) {
    Vec2 a, b;
    if (!projection.Project(pose.position_m[j], pelvis, &a) || !projection.Project(pose.tip_m[j], pelvis, &b)) continue;
    bones.start_px.push_back(a);
    bones.tip_px.push_back(b);
  }
  return bones;
}

ReprojectedBones ReprojectPose(const SkeletonPose& pose, const ViewAngles& view, double scale_px_per_m,
                               const Vec2& pelvis_px) {
  return ReprojectPose(pose, EstimateProjection(view, scale_px_per_m, pelvis_px));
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
  const std::optional<Vec2> anchor = EstimateAnchorPx(detection, estimate);
  if (!anchor) return false;
  DrawReprojectedBones(ReprojectPose(pose, EstimateProjection(estimate, *anchor)), image);
  return true;
}

cv::Mat MissingFrameImage(const cv::Mat& last, uint64_t frame_index) {
  if (last.empty() || last.type() != CV_8UC3)
    throw std::invalid_argument("MissingFrameImage: expected a non-empty CV_8UC3 image");
  cv::Mat out = last * 0.5;
  cv::putText(out, "frame " + std::to_string(frame_index) + ": no image in the stream (3-D: the prediction)",
              cv::Point(12, out.rows - 16), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return out;
}

}  // namespace hgpt::pipeline
