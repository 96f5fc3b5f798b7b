#pragma once
// Dear ImGui widgets of `hgptrack gui`, drawn with ImDrawList (ImPlot is not
// available): the latent space with its particles, the view-sphere map, and
// the estimated skeleton in an orbiting view. Main (GUI) thread only; each
// draws into the current ImGui window at the cursor.

#include <imgui.h>

#include <optional>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/geometry/view_sphere.h"
#include "core/tracking/tracker.h"
#include "render/body_draw_list.h"

namespace hgpt::gui {

// Which 2-D picture of the 3-D latent space to draw.
enum class LatentAxes {
  kPca,  // the two principal axes of the training latent points
  k12,   // latent dimensions 1 and 2
  k13,   // 1 and 3
  k23,   // 2 and 3
};

// A fixed linear map from the 3-D latent space to the plot plane.
class LatentProjection {
 public:
  LatentProjection() = default;
  // From the training latent points (N x 3, N >= 1). For kPca the axes are
  // the eigenvectors of the two largest eigenvalues of their covariance.
  LatentProjection(const MatX& training_latent, LatentAxes axes);
  // The plot-plane point of a latent point.
  Vec2 Project(const LatentPoint& x) const { return basis_ * (x - mean_); }

 private:
  Vec3 mean_ = Vec3::Zero();
  Mat23 basis_ = Mat23::Identity();
};

// What the latent plot shows.
struct LatentPlotInput {
  const MatX* training_latent = nullptr;           // N x 3, required
  std::vector<int> sequence_starts;                // first frame of every training sequence
  const std::vector<LatentPoint>* particles = nullptr;  // full-body latent of each particle, may be null
  const std::vector<double>* weights = nullptr;    // their normalised weights (same size), may be null
  std::optional<LatentPoint> estimate;             // the frame's estimate
  std::optional<LatentPoint> nearest_training;     // latent point of the nearest training frame
};

// The training trajectory (grey polyline per sequence, dot at each start),
// the particles (orange; radius and opacity grow with weight x N), and the
// estimate (red cross), equal axes, in a `size` box.
void DrawLatentPlot(const LatentProjection& projection, const LatentPlotInput& input, ImVec2 size);

// What the view-sphere map shows.
struct ViewMapInput {
  const std::vector<ViewAngles>* model_views = nullptr;  // views that have models (small grey dots), may be null
  const std::vector<ViewAngles>* particles = nullptr;    // particle views, may be null
  const std::vector<double>* weights = nullptr;          // their weights, may be null
  std::optional<ViewAngles> estimate;                    // the frame's estimate (red cross)
  std::optional<ViewAngles> truth;                       // the true view when known (green ring)
  // The view posterior's modes (cyan ellipses of their spread, labelled with
  // their weight; docs/design.md 4.1), may be null.
  const std::vector<ViewMode>* modes = nullptr;
};

// An equirectangular map of the view sphere: theta 0..360 left to right,
// phi +90 at the top to -90 at the bottom, grid every 45 / 30 degrees.
void DrawViewMap(const ViewMapInput& input, ImVec2 size);

// The camera of the orbiting 3-D view, around the pelvis of a body in the
// heading frame (view_sphere.h: +Y up, facing +Z).
struct OrbitView {
  double azimuth_deg = 35.0;    // camera direction about +Y, 0 = in front of the body
  double elevation_deg = 12.0;  // above the horizontal
  double distance_m = 4.5;      // from the orbit centre; > 0
  double vertical_fov_deg = 40.0;
};

// The body as depth-sorted thick lines and discs over a ground grid, through
// a pinhole camera on the orbit. With `interactive`, dragging in the box
// turns the view and the mouse wheel zooms (*view is updated).
void DrawBodyOrbit(const BodyDrawList& body, OrbitView* view, ImVec2 size, bool interactive);

}  // namespace hgpt::gui
