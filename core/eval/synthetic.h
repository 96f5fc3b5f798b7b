#pragma once
// Synthetic 2-D observations from motion capture, for the tracking
// experiments (docs/design.md 5: E2-E4 and beyond): the five extremities and the
// pelvis seen by a camera, with optional pixel noise and dropped points, and
// the ground truth to score against.

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/pinhole.h"
#include "core/geometry/view_sphere.h"
#include "core/mocap/features.h"
#include "core/mocap/skeleton.h"
#include "core/tracking/observation.h"

namespace hgpt {

enum class SyntheticCameraKind {
  // The view relative to the body stays fixed (paper 4.2 and 5.3 test 1):
  // weak perspective at a fixed scale, pelvis at the image centre.
  kFixedView,
  // A static pinhole camera placed at `view` and `distance_m` from the
  // pelvis at the anchor frame (SyntheticOptions::static_anchor), relative
  // to the person's heading then; the person walks (and turns), so the
  // relative view changes (paper 5.3 test 2). A point outside the image, or
  // less than 5 cm in front of the camera, is not observed: the camera sees
  // only its image.
  kStaticCamera,
};

// Where a static camera is placed: relative to the first frame, or to the
// middle frame of the clip, so that a camera that frames the whole path sees
// the walker come and go (the paper's test 2 used a studio camera that saw
// the whole walk).
enum class StaticAnchor { kFirstFrame, kPathMiddle };

struct SyntheticOptions {
  SyntheticCameraKind camera = SyntheticCameraKind::kFixedView;
  ViewAngles view{180.0, 0.0};   // relative view (fixed) or view at the anchor frame (static)
  double scale_px_per_m = 200.0; // weak-perspective scale (fixed view)
  double distance_m = 5.0;       // camera distance at the anchor frame (static)
  double focal_px = 1000.0;      // focal length (static)
  int image_width = 640;         // image size; the pelvis is at its centre at the anchor frame (static)
  int image_height = 480;
  double noise_px = 0.0;         // std of Gaussian pixel noise on every point
  double drop_fraction = 0.0;    // probability that an extremity is unobserved
  bool drop_pelvis = false;      // whether the pelvis can be dropped too
  double turn_rate_deg_per_s = 0.0;  // extra heading turn added to the walker (static camera)
  StaticAnchor static_anchor = StaticAnchor::kFirstFrame;  // static camera: the frame `view` and `distance_m` refer to
  // Static camera: back away along the view direction from distance_m (in
  // steps of 5 %) until every frame's six points project inside the image,
  // as a studio camera frames the whole walk; SyntheticClip::camera tells
  // where it ended up.
  bool frame_whole_path = false;
  uint64_t seed = 1;             // noise and drops
  bool Check(std::string* error) const;
};

struct SyntheticClip {
  ObservationSequence observations;
  MatX y_all_truth;                      // N x D, feature layout of the motion
  std::vector<ViewAngles> true_views;    // relative view per frame
  std::vector<double> true_scale_px_per_m;
  Motion motion;                         // the clip's motion (after any added turn)
  PinholeCamera camera;                  // static camera (kStaticCamera)
};

// Observations of frames [first, first + count) of `motion` (already at the
// tracking frame rate). Throws std::invalid_argument for a bad frame range.
SyntheticClip MakeSyntheticClip(const Motion& motion, int first, int count, const SyntheticOptions& options);

}  // namespace hgpt
