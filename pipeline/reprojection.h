#pragma once
// Drawing an estimate on its frame: the one reprojection of the product
// (track's overlay and the GUI's video panel). The estimate's pose is in the
// heading frame with the pelvis at the origin; weak perspective
// (ProjectWeakPerspective, paper eq. 23's S * P_V) at the estimated view and
// scale places it about the pelvis in the image.

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

#include "core/geometry/pinhole.h"
#include "core/mocap/skeleton.h"
#include "core/tracking/tracker.h"
#include "vision/detector.h"

namespace hgpt::pipeline {

// Where the estimate's pelvis goes in the image: the observed pelvis, else
// the chosen silhouette's centroid when the detector found a person, else
// nothing (the estimate is not drawn: there is nothing to anchor it to).
std::optional<Vec2> PelvisAnchorPx(const vision::Detection& detection);
// Where an estimate is drawn: where its fit put the pelvis
// (PoseEstimate::pelvis_px), else PelvisAnchorPx (docs/design.md: The
// fitted pelvis).
std::optional<Vec2> EstimateAnchorPx(const vision::Detection& detection, const PoseEstimate& estimate);

// The image point of a pose point for an estimate drawn at an anchor: weak
// perspective at the estimate's view and scale about the anchor and, when
// the estimate's S and view belong to the virtual camera along the ray
// (PoseEstimate::ray_camera_*), through that camera back to the image
// (docs/design.md: The camera along the ray).
class EstimateProjection {
 public:
  EstimateProjection(const ViewAngles& view, double scale_px_per_m, const Vec2& anchor_px,
                     double ray_camera_focal_px = 0.0, const std::optional<Vec2>& ray_camera_principal_point_px = {});
  EstimateProjection(const PoseEstimate& estimate, const Vec2& anchor_px)
      : EstimateProjection(estimate.view, estimate.scale_px_per_m, anchor_px, estimate.ray_camera_focal_px,
                           estimate.ray_camera_principal_point_px) {}
  // The pixel of `q` (pose frame) for a pose whose pelvis is `pelvis`; false
  // for a point the virtual camera cannot map back (behind the camera).
  bool Project(const Vec3& q, const Vec3& pelvis, Vec2* px) const;

 private:
  ViewAngles view_;
  double scale_px_per_m_;
  Vec2 anchor_px_;
  std::optional<RayCamera> camera_;
  Vec2 principal_point_px_ = Vec2::Zero();  // the virtual camera's, where the anchor goes
};

// Every bone of `pose` (start, tip) in pixels about `pelvis_px`; a bone with
// an end that does not map back is left out.
struct ReprojectedBones {
  std::vector<Vec2> start_px;
  std::vector<Vec2> tip_px;
};
ReprojectedBones ReprojectPose(const SkeletonPose& pose, const EstimateProjection& projection);
// Weak perspective about the pelvis in the image.
ReprojectedBones ReprojectPose(const SkeletonPose& pose, const ViewAngles& view, double scale_px_per_m,
                               const Vec2& pelvis_px);

// Draws the bones as one-colour lines (the estimate stands out from the
// body's own side colours) on a CV_8UC3 image.
void DrawReprojectedBones(const ReprojectedBones& bones, cv::Mat* image);

// Both, when the frame's estimate started and has an anchor; returns whether it drew.
bool DrawEstimate(const vision::Detection& detection, const PoseEstimate& estimate, const SkeletonPose& pose,
                  cv::Mat* image);

// What a frame without an image shows (docs/formats.md: Frames missing from
// the stream): `last`, the last image the stream gave (CV_8UC3, not
// modified), at half brightness, labelled with this frame's number. Throws
// std::invalid_argument for an empty or non-CV_8UC3 `last`.
cv::Mat MissingFrameImage(const cv::Mat& last, uint64_t frame_index);

}  // namespace hgpt::pipeline
