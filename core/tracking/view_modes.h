#pragma once
// The view posterior of a frame as a few modes (docs/design.md 4.1): the
// particles' views clustered greedily on the sphere, so a posterior split
// between mirror views (front/back, left/right) is reported as two modes
// instead of a weighted mean that lies between them.

#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/geometry/view_sphere.h"

namespace hgpt {

struct ViewModeOptions {
  // A mode takes every not yet assigned particle within this great-circle
  // angle of its seed, degrees, in (0, 180].
  double radius_deg = 25.0;
  // At most this many modes are reported (the heaviest), >= 1.
  int max_modes = 4;
  // Modes lighter than this fraction of the total weight are not reported,
  // in [0, 1).
  double min_weight = 0.02;
  bool Check(std::string* error) const;
};

// One mode of the view posterior.
struct ViewMode {
  ViewAngles view;          // weighted mean direction of its particles
  double weight = 0.0;      // its share of the total weight, in [0, 1]
  double spread_deg = 0.0;  // weighted RMS great-circle distance of its particles from `view`
  int num_particles = 0;    // particles assigned to it
};

// Greedy clustering by weight: the heaviest unassigned particle seeds a mode
// that takes every unassigned particle within radius_deg of it; repeat until
// none is left. Modes come heaviest first (ties: the earlier seed). Weights
// need not be normalised but must be >= 0 with a positive sum; throws
// std::invalid_argument otherwise or when the sizes differ.
std::vector<ViewMode> ClusterViewModes(const std::vector<ViewAngles>& views, const std::vector<double>& weights,
                                       const ViewModeOptions& options);

// The pose posterior's heaviest mode in a latent space (docs/design.md: The
// pose estimate): the same greedy clustering, by Euclidean distance `radius`
// (> 0) between latent points. Particles with zero weight are ignored.
struct LatentMode {
  LatentPoint mean = LatentPoint::Zero();  // weighted mean of its particles
  double weight = 0.0;                      // its share of the total weight, in (0, 1]
  int num_particles = 0;
};
// The heaviest of the first `max_modes` (>= 1) modes, which bounds the cost
// at max_modes passes over the particles for a posterior spread thin (the
// search also stops once no mode left could outweigh the best). Weights need
// not be normalised but must be >= 0 with a positive sum; throws
// std::invalid_argument otherwise, for sizes that differ, a radius that is
// not > 0 or max_modes < 1.
LatentMode HeaviestLatentMode(const std::vector<LatentPoint>& points, const std::vector<double>& weights,
                              double radius, int max_modes = 16);

}  // namespace hgpt
