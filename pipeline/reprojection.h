#pragma once
// Drawing an estimate on its frame: the one reprojection of the product
// (track's overlay and the GUI's video panel). The estimate's pose is in the
// heading frame with the pelvis at the origin; weak perspective
// (ProjectWeakPerspective, paper eq. 23's S * P_V) at the estimated view and
// scale places it about the pelvis in the image.

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

#include "core/mocap/skeleton.h"
#include "core/tracking/tracker.h"
#include "vision/detector.h"

namespace hgpt::pipeline {

// Where the estimate's pelvis goes in the image: the observed pelvis, else
// the chosen silhouette's centroid when the detector found a person, else
// nothing (the estimate is not drawn: there is nothing to anchor it to).
std::optional<Vec2> PelvisAnchorPx(const vision::Detection& detection);

// Every bone of `pose` (start, tip) in pixels about `pelvis_px`.
struct ReprojectedBones {
  std::vector<Vec2> start_px;
  std::vector<Vec2> tip_px;
};
ReprojectedBones ReprojectPose(const SkeletonPose& pose, const ViewAngles& view, double scale_px_per_m,
                               const Vec2& pelvis_px);

// Draws the bones as one-colour lines (the estimate stands out from the
// body's own side colours) on a CV_8UC3 image.
void DrawReprojectedBones(const ReprojectedBones& bones, cv::Mat* image);

// Both, when the frame's estimate started and has an anchor; returns whether it drew.
bool DrawEstimate(const vision::Detection& detection, const PoseEstimate& estimate, const SkeletonPose& pose,
                  cv::Mat* image);

}  // namespace hgpt::pipeline
