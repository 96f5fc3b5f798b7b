#pragma once
// The view sphere around the pelvis (paper section 5.1, Fig. 6) and the weak
// perspective projection of docs/design.md section 2.
//
// Frames. World: CMU's, metres, +Y up, ground plane XZ. Body heading frame:
// the pelvis at the origin, +Y up, the person facing +Z (CMU's rest facing),
// their left along +X. A view V = (theta, phi) puts a camera on the sphere at
// direction d = (sin(theta) cos(phi), sin(phi), cos(theta) cos(phi)) from the
// pelvis, looking at it: theta = 0 sees the front, theta = 180 the back,
// theta = 90 the person's left side, phi = 90 looks down from above.
// Image axes follow OpenCV: u to the right, v down.

#include <string>
#include <vector>

#include "core/common/eigen_types.h"

namespace hgpt {

struct ViewAngles {
  double theta_deg = 0.0;  // azimuth, [0, 360)
  double phi_deg = 0.0;    // elevation, [-90, 90]
};

// Rows: the camera's right axis and down axis, in the body heading frame.
// The right axis (cos theta, 0, -sin theta) is horizontal for every view, so
// the map is smooth through the poles.
Mat23 ProjectionRows(const ViewAngles& view);

// Unit direction from the pelvis to the camera.
Vec3 ViewDirection(const ViewAngles& view);

// The inverse: the view of a direction (any length) from the pelvis to the
// camera in the heading frame. Straight up or down gives theta = 0; the zero
// vector gives (0, 0).
ViewAngles ViewFromDirection(const Vec3& direction);

// Weak perspective (docs/design.md 2): u = S * P_V (p - pelvis), S in px per metre.
Vec2 ProjectWeakPerspective(const ViewAngles& view, double scale_px_per_m,
                            const Vec3& point_in_heading, const Vec3& pelvis_in_heading);

// Wraps an angle to [0, 360).
double WrapDeg360(double angle_deg);
// Wraps an angle to (-180, 180].
double WrapDeg180(double angle_deg);
// Great-circle angle between two views, degrees.
double ViewDistanceDeg(const ViewAngles& a, const ViewAngles& b);

// A regular grid on the view sphere (paper 5.3.1: every 5 degrees, azimuth
// 0..355, elevation -90..90). The poles are kept once per azimuth so indexing
// stays regular; callers that want unique views can skip them.
struct ViewGridOptions {
  double theta_step_deg = 5.0;  // azimuth spacing; must divide 360
  double theta_offset_deg = 0.0; // azimuth of the first column, [0, theta_step_deg)
  double phi_step_deg = 5.0;    // elevation spacing; must divide phi range
  double phi_min_deg = -90.0;   // lowest elevation
  double phi_max_deg = 90.0;    // highest elevation
  bool Check(std::string* error) const;
};

class ViewGrid {
 public:
  explicit ViewGrid(const ViewGridOptions& options = {});
  int NumTheta() const { return num_theta_; }
  int NumPhi() const { return num_phi_; }
  int Size() const { return num_theta_ * num_phi_; }
  // Index of (theta index i, phi index j).
  int Index(int i_theta, int j_phi) const { return j_phi * num_theta_ + i_theta; }
  ViewAngles View(int index) const;
  // Nearest grid view to an arbitrary view (great-circle distance).
  int Nearest(const ViewAngles& view) const;
  const ViewGridOptions& options() const { return options_; }

 private:
  ViewGridOptions options_;
  int num_theta_ = 0;
  int num_phi_ = 0;
};

}  // namespace hgpt
