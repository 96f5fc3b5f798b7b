#include "core/geometry/view_sphere.h"
#include "core/common/check_option.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.h"
#include "core/common/input_limits.h"

namespace hgpt {
namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

Vec3 ViewDirection(const ViewAngles& view) {
  const double t = view.theta_deg * kDegToRad;
  const double p = view.phi_deg * kDegToRad;
  return Vec3(std::sin(t) * std::cos(p), std::sin(p), std::cos(t) * std::cos(p));
}

ViewAngles ViewFromDirection(const Vec3& d) {
  const double horizontal = std::hypot(d.x(), d.z());
  ViewAngles v;
  v.phi_deg = horizontal > 0.0 || d.y() != 0.0 ? std::atan2(d.y(), horizontal) / kDegToRad : 0.0;
  v.theta_deg = horizontal > 0.0 ? WrapDeg360(std::atan2(d.x(), d.z()) / kDegToRad) : 0.0;
  return v;
}

Mat23 ProjectionRows(const ViewAngles& view) {
  const double t = view.theta_deg * kDegToRad;
  const Vec3 forward = -ViewDirection(view);
  const Vec3 right(std::cos(t), 0.0, -std::sin(t));
  const Vec3 down = forward.cross(right);
  Mat23 rows;
  rows.row(0) = right.transpose();
  rows.row(1) = down.transpose();
  return rows;
}

Vec2 ProjectWeakPerspective(const ViewAngles& view, double scale_px_per_m,
                            const Vec3& point_in_heading, const Vec3& pelvis_in_heading) {
  return scale_px_per_m * (ProjectionRows(view) * (point_in_heading - pelvis_in_heading));
}

double WrapDeg360(double angle_deg) {
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0) a += 360.0;
  if (a >= 360.0) a -= 360.0;
  return a;
}

double WrapDeg180(double angle_deg) {
  double a = WrapDeg360(angle_deg);
  return a > 180.0 ? a - 360.0 : a;
}

double ViewDistanceDeg(const ViewAngles& a, const ViewAngles& b) {
  // atan2 of sine and cosine keeps precision for nearly equal views.
  const Vec3 da = ViewDirection(a);
  const Vec3 db = ViewDirection(b);
  return std::atan2(da.cross(db).norm(), da.dot(db)) / kDegToRad;
}

bool ViewGridOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (!(theta_step_deg > 0.0) || theta_step_deg > 360.0)
    return fail("theta_step_deg must be in (0, 360] (got " + std::to_string(theta_step_deg) + ")");
  const double nt = 360.0 / theta_step_deg;
  if (std::abs(nt - std::round(nt)) > 1e-9)
    return fail("theta_step_deg must divide 360 (got " + std::to_string(theta_step_deg) + ")");
  if (!(theta_offset_deg >= 0.0 && theta_offset_deg < theta_step_deg))
    return fail("theta_offset_deg must be in [0, theta_step_deg) (got " + std::to_string(theta_offset_deg) + ")");
  if (!(phi_min_deg >= -90.0 && phi_max_deg <= 90.0 && phi_min_deg <= phi_max_deg))
    return fail("phi range must satisfy -90 <= phi_min_deg <= phi_max_deg <= 90 (got " +
                std::to_string(phi_min_deg) + ", " + std::to_string(phi_max_deg) + ")");
  if (!(phi_step_deg > 0.0))
    return fail("phi_step_deg must be > 0 (got " + std::to_string(phi_step_deg) + ")");
  const double np = (phi_max_deg - phi_min_deg) / phi_step_deg;
  if (std::abs(np - std::round(np)) > 1e-9)
    return fail("phi_step_deg must divide phi_max_deg - phi_min_deg (got " +
                std::to_string(phi_step_deg) + ")");
  // Counted in doubles: a tiny step must not overflow the int of ViewGrid.
  const double views = std::round(nt) * (std::round(np) + 1.0);
  if (views > static_cast<double>(kMaxViewGridViews))
    return fail("the grid would have " + std::to_string(views) + " views; " +
                LimitText("a view grid", kMaxViewGridViews, "views"));
  return true;
}

ViewGrid::ViewGrid(const ViewGridOptions& options) : options_(options) {
  ThrowIfInvalid(options_);
  num_theta_ = static_cast<int>(std::lround(360.0 / options_.theta_step_deg));
  num_phi_ = static_cast<int>(
                 std::lround((options_.phi_max_deg - options_.phi_min_deg) / options_.phi_step_deg)) + 1;
}

ViewAngles ViewGrid::View(int index) const {
  const int i = index % num_theta_;
  const int j = index / num_theta_;
  return {WrapDeg360(options_.theta_offset_deg + i * options_.theta_step_deg),
          options_.phi_min_deg + j * options_.phi_step_deg};
}

int ViewGrid::Nearest(const ViewAngles& view) const {
  // The nearest grid view is a corner of the grid cell holding the view.
  const double ft = WrapDeg360(view.theta_deg - options_.theta_offset_deg) / options_.theta_step_deg;
  const double fp = (std::clamp(view.phi_deg, options_.phi_min_deg, options_.phi_max_deg) -
                     options_.phi_min_deg) / options_.phi_step_deg;
  const int i0 = static_cast<int>(std::floor(ft));
  const int j0 = std::min(static_cast<int>(std::floor(fp)), num_phi_ - 1);
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int dj = 0; dj <= 1; ++dj) {
    const int j = std::min(j0 + dj, num_phi_ - 1);
    for (int di = 0; di <= 1; ++di) {
      const int i = (i0 + di) % num_theta_;
      const int k = Index(i, j);
      const double d = ViewDistanceDeg(view, View(k));
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
  }
  return best;
}

}  // namespace hgpt
