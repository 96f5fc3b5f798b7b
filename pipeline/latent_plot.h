#pragma once
// Panels of 3-D latent trajectories drawn with OpenCV (paper Fig. 2 and 3):
// each point is projected by one fixed oblique (cabinet) projection, each
// panel is scaled to its own points, and panels are laid out in rows. Also
// the choice of particles the GUI's latent panel draws for one motion.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/tracking/tracker.h"

namespace hgpt::pipeline {

// One trajectory of a panel: N x 3 latent points (rows), drawn as a polyline
// and optionally with a dot per point; the first point can be ringed.
struct LatentSeries {
  MatX points;
  cv::Scalar color{0, 0, 0};  // BGR
  int thickness = 1;
  bool dots = false;
  bool mark_start = false;
};

struct LatentPanel {
  std::string title;     // first caption line, e.g. "(a) full-body X_all"
  std::string subtitle;  // second caption line (may be empty)
  std::vector<LatentSeries> series;
};

// The oblique projection of a latent point to the plane (x1 right, x2 up,
// x3 receding at 45 degrees, half length).
cv::Point2d ObliqueProjection(const Eigen::Ref<const VecX>& x);

// Draws rows of panels (panel_px square each) with a label above each row on
// a white image (BGR, 8-bit). Rows may have different panel counts.
cv::Mat DrawLatentPanels(const std::vector<std::vector<LatentPanel>>& rows,
                         const std::vector<std::string>& row_labels, int panel_px = 300);

// Writes an image as PNG; throws InputError naming the path on failure.
void WritePng(const cv::Mat& image, const std::string& path);

// The particles of one motion, in that motion's full-body latent space: each
// particle's x_all is lifted by its own motion's models (docs/design.md:
// Several motions), so the latent spaces of two motions are not comparable
// and a plot shows one of them with only its particles.
struct MotionParticles {
  std::vector<LatentPoint> x_all;  // the particles labelled `motion`, in snapshot order
  // Their weights times N / x_all.size() (N: every particle), so that a
  // plot that sizes a particle by weight x (particles drawn) sizes it by
  // weight x N, as when every particle is drawn; empty without weights.
  std::vector<double> weight;
  int num_other = 0;           // particles of other motions
  double other_weight = 0.0;   // their summed weight (0 without weights)
};

// The particles of `snapshot` whose motion label is `motion`. A snapshot
// without labels (an older tracker) counts every particle as motion 0.
// Throws std::invalid_argument when the labels or weights are not one per particle.
MotionParticles ParticlesOfMotion(const ParticleSnapshot& snapshot, int motion);

}  // namespace hgpt::pipeline
