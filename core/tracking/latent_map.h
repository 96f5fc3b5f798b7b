#pragma once
// Moving a particle between view models (docs/design.md section 4): the latent
// spaces of two per-view GPDMs are different spaces, but both are learned on
// the same training frames. A point of model A is projected onto A's training
// trajectory (nearest segment between consecutive frames of one sequence) and
// mapped to the same place on B's trajectory.

#include <vector>

#include "core/common/eigen_types.h"

namespace hgpt {

// Where a latent point sits on a training trajectory.
struct TrajectoryPosition {
  int frame = 0;         // start of the nearest segment (a training frame)
  double fraction = 0;   // position along the segment to frame + 1, in [0, 1]
  double distance = 0;   // from the point to the segment
};

// Nearest point of the polyline through the rows of `latent` (N x q, q = 3),
// segments only within a sequence; `sequence_starts` lists the first row of
// each sequence (empty: one sequence).
TrajectoryPosition ProjectOntoTrajectory(const LatentPoint& x, const MatX& latent,
                                         const std::vector<int>& sequence_starts);

// The point at a trajectory position of another model's latent rows.
LatentPoint PointOnTrajectory(const TrajectoryPosition& position, const MatX& latent);

// Maps a latent point of model A to model B through the shared frames.
LatentPoint MapLatentBetweenModels(const LatentPoint& x_in_a, const MatX& latent_a, const MatX& latent_b,
                                   const std::vector<int>& sequence_starts);

}  // namespace hgpt
