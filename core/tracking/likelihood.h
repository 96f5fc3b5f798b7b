#pragma once
// The observation model (paper eq. 23) over the extremities observed in a
// frame, invariant to left/right label swaps of hands and of feet.

#include <cmath>
#include <optional>
#include <string>

#include "core/common/eigen_types.h"
#include "core/geometry/pinhole.h"
#include "core/tracking/observation.h"

namespace hgpt {

struct LikelihoodOptions {
  double sigma_px = 6.0;   // sigma of eq. 23, pixels
  bool swap_hands = true;  // also try the left/right swap of the hands
  bool swap_feet = true;   // also try the left/right swap of the feet
  // Each visible point's squared residual is weighted by its confidence c
  // raised to this power, i.e. its sigma is sigma_px / c^(p/2)
  // (docs/design.md: Point confidences). 0 weighs every point alike, as the
  // paper's eq. 23 does; 1 treats c as the point's precision relative to a
  // sure point.
  double confidence_power = 1.0;
  // true: the weights are rescaled to sum to the number of points in the
  // sum, so confidences only share the evidence out among a frame's points
  // and the likelihood's overall sharpness (sigma_px) stays as tuned;
  // false: they are absolute precisions, and a frame of unsure points
  // counts for less than a frame of sure ones.
  bool confidence_relative = false;
  bool Check(std::string* error) const;
};

// Result of one evaluation.
struct LikelihoodTerm {
  double log_likelihood = 0.0;  // -1/(2 sigma^2) * sum of squared pixel residuals
  double sum_sq_px = 0.0;       // that sum (best swap), each term weighted by its confidence weight
  double sum_weight = 0.0;      // the weights of the points in the sum
  int num_points = 0;           // extremities that entered the sum
  bool hands_swapped = false;   // the best assignment swapped the hands
  bool feet_swapped = false;    // ... and the feet
  // Where the best fit puts the model's pelvis, in the observations'
  // pixels: the anchor itself (EvaluateLikelihood), or the translation that
  // best aligns the points (EvaluateLikelihoodFreePelvis; unset with no point
  // in the sum).
  std::optional<Vec2> pelvis_px;
};

// log p(I | Phi) of eq. 23: `predicted_rel_px` holds the five predicted
// extremities relative to the pelvis, already in pixels (S * y_j);
// observations are taken relative to `pelvis_px`. Missing points are left
// out, never filled; with no point observed the result is 0 for every
// particle. The best of the allowed swaps is used. A point's residual is
// weighted by its confidence (LikelihoodOptions::confidence_power); a point
// keeps its confidence under a swap, since the weight belongs to the
// observation.
LikelihoodTerm EvaluateLikelihood(const Extremities2D& predicted_rel_px, const FrameObservation& obs,
                                  const Vec2& pelvis_px, const LikelihoodOptions& options);

// The same with the pelvis position free: a translation set to the one that
// best aligns the visible points (their weighted mean residual), so only the shape of
// the observed points counts. When the pelvis is observed it enters as one
// more shape point (predicted at the origin) instead of as the anchor: a
// silhouette detector's pelvis is a heuristic whose bias would otherwise
// shift every other point.
LikelihoodTerm EvaluateLikelihoodFreePelvis(const Extremities2D& predicted_rel_px, const FrameObservation& obs,
                                            const LikelihoodOptions& options);

// docs/design.md: The camera along the ray. A frame's ray: the real
// camera's focal length and principal point, and the pixel the ray goes
// through. The virtual camera along it depends on the elevation it is seen
// at, which each particle (and each grid view of the start search) has its own.
struct FrameRay {
  double focal_px = 0.0;
  Vec2 principal_point_px = Vec2::Zero();
  Vec2 anchor_px = Vec2::Zero();
  RayCamera CameraAt(double phi_deg) const { return RayCamera(focal_px, principal_point_px, anchor_px, phi_deg); }
  // |((u - cx) / f, (v - cy) / f, 1)| of the anchor.
  double RayLength() const { return std::hypot(1.0, ((anchor_px - principal_point_px) / focal_px).norm()); }
};

// The ray of a frame: through the observed pelvis, else through the mean of
// the visible extremities; unset with no point seen.
std::optional<FrameRay> RayOfFrame(const FrameObservation& obs, double focal_px, const Vec2& principal_point_px);

// The frame as `camera` sees it: every visible point mapped by ToVirtual;
// a point it cannot map (90 degrees or more off the ray) is left out.
FrameObservation SeenBy(const FrameObservation& obs, const RayCamera& camera);

}  // namespace hgpt

