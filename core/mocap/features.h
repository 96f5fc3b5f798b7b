#pragma once
// Feature vectors for learning (docs/design.md section 2).
//
// y_all(n): every rotational channel in degrees; the root's rotation has its
// heading (yaw about +Y) removed and is re-expressed in the root's own
// channel order; root translation is dropped. What was removed is kept per
// frame as RootMotion so a motion can be rebuilt and so the tracker can use
// it (paper section 5.2, Fig. 9).

#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/extremities.h"
#include "core/mocap/skeleton.h"

namespace hgpt {

struct RootMotion {
  double heading_deg = 0.0;        // yaw of the body's facing (+Z) about +Y, world frame;
                                   // unwrapped (continuous) over the motion
  double d_heading_deg = 0.0;      // heading(n) - heading(n-1), wrapped to (-180, 180]; 0 at n = 0
  Vec2 d_ground_m = Vec2::Zero();  // ground-plane step (x = left, y = forward) in the frame-(n-1) heading frame
  double height_m = 0.0;           // root height above the world origin
  Vec3 position_m = Vec3::Zero();  // root world position
};

struct FeatureSet {
  MatX y_all;                         // N x D_all, degrees
  std::vector<std::string> names;     // column labels, "lfemur.rx"; root columns "root.rx"...
  std::vector<int> channel_of_column; // y_all column -> frame-vector channel
  std::vector<RootMotion> root;       // per row
  std::vector<int> source_frame;      // row -> frame index of the motion it came from
};

// Features of every frame of a motion (subsample first with Subsample()).
// heading = atan2(f.x, f.z) of f = world_from_root * +Z; the root columns are
// the Euler angles (root channel order) of pre^-1 * Ry(-heading) * world_from_root,
// continuous across frames. Throws InputError if the root lacks 3 rotations.
FeatureSet ExtractFeatures(const Motion& motion);

// Rebuilds a frame vector from a y_all row and a root placement: the inverse
// of ExtractFeatures for one frame (heading and position re-applied).
VecX FrameFromFeatures(const Skeleton& skeleton, const FeatureSet& layout, const VecX& y_all_row,
                       double heading_deg, const Vec3& root_position_m);

// The same with the heading removed and the root at the origin: the pose in
// the body heading frame (view_sphere.h), used by the per-view models.
VecX HeadingFrameFromFeatures(const Skeleton& skeleton, const FeatureSet& layout,
                              const VecX& y_all_row);

// Column indices of y_all holding the extremity bones' angles (paper 4.1:
// head, hands, feet and toes; docs/design.md section 2).
std::vector<int> ExtremityAngleColumns(const FeatureSet& features);

// The five extremities relative to the pelvis in the body heading frame for
// every row (N x 15: x, y, z of head, left hand, right hand, left foot, right
// foot).
MatX ExtremitiesInHeadingFrame(const Motion& motion, const FeatureSet& features);

// Weak-perspective projection (docs/design.md 2) of ExtremitiesInHeadingFrame rows
// for one view: N x 10 (u, v of each extremity), pixels at scale S.
MatX ProjectExtremities(const MatX& extremities_in_heading, const ViewAngles& view,
                        double scale_px_per_m);

}  // namespace hgpt
