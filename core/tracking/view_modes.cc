#include "core/tracking/view_modes.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/common/check_option.h"

namespace hgpt {

bool ViewModeOptions::Check(std::string* error) const {
  const OptionFailure fail(error);
  if (!(radius_deg > 0.0 && radius_deg <= 180.0))
    return fail("radius_deg must be in (0, 180] (got " + std::to_string(radius_deg) + ")");
  if (max_modes < 1) return fail("max_modes must be >= 1 (got " + std::to_string(max_modes) + ")");
  if (!(min_weight >= 0.0 && min_weight < 1.0))
    return fail("min_weight must be in [0, 1) (got " + std::to_string(min_weight) + ")");
  return true;
}

namespace {

// The checks both clusterings make: one weight per item (`items` of them,
// called `what`), each >= 0 and finite, with a positive sum, which is
// returned. Throws std::invalid_argument naming `who` otherwise.
double CheckedWeightTotal(const char* who, size_t items, const char* what, const std::vector<double>& weights) {
  if (items != weights.size())
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(items) + " " + what + " but " +
                                std::to_string(weights.size()) + " weights");
  double total = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument(std::string(who) + ": a weight is negative or not finite");
    total += w;
  }
  if (!(total > 0.0)) throw std::invalid_argument(std::string(who) + ": the weights sum to zero");
  return total;
}

// The items heaviest first; a stable sort keeps their order for equal
// weights, so the clustering depends on nothing but its input.
std::vector<int> HeaviestFirst(const std::vector<double>& weights) {
  std::vector<int> order(weights.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return weights[a] > weights[b]; });
  return order;
}

}  // namespace

std::vector<ViewMode> ClusterViewModes(const std::vector<ViewAngles>& views, const std::vector<double>& weights,
                                       const ViewModeOptions& options) {
  const double total = CheckedWeightTotal("ClusterViewModes", views.size(), "views", weights);
  const int n = static_cast<int>(views.size());
  std::vector<Vec3> dir(n);
  for (int i = 0; i < n; ++i) dir[i] = ViewDirection(views[i]);
  const std::vector<int> order = HeaviestFirst(weights);
  const double cos_radius = std::cos(options.radius_deg * M_PI / 180.0);
  std::vector<bool> assigned(n, false);
  std::vector<ViewMode> modes;
  std::vector<int> members;
  for (int seed : order) {
    if (assigned[seed]) continue;
    members.clear();
    for (int i = 0; i < n; ++i) {
      if (!assigned[i] && dir[i].dot(dir[seed]) >= cos_radius) {
        assigned[i] = true;
        members.push_back(i);
      }
    }
    double w = 0.0;
    Vec3 mean = Vec3::Zero();
    for (int i : members) {
      w += weights[i];
      mean += weights[i] * dir[i];
    }
    ViewMode m;
    m.num_particles = static_cast<int>(members.size());
    m.weight = w / total;
    // Zero-weight members only: the seed's own view.
    m.view = mean.norm() > 0.0 ? ViewFromDirection(mean) : views[seed];
    const Vec3 centre = ViewDirection(m.view);
    double ss = 0.0;
    for (int i : members) {
      const double a = std::acos(std::clamp(dir[i].dot(centre), -1.0, 1.0)) * 180.0 / M_PI;
      ss += weights[i] * a * a;
    }
    m.spread_deg = w > 0.0 ? std::sqrt(ss / w) : 0.0;
    modes.push_back(m);
  }
  std::stable_sort(modes.begin(), modes.end(), [](const ViewMode& a, const ViewMode& b) { return a.weight > b.weight; });
  std::vector<ViewMode> out;
  for (const ViewMode& m : modes) {
    if (static_cast<int>(out.size()) >= options.max_modes) break;
    if (m.weight < options.min_weight && !out.empty()) break;
    out.push_back(m);
  }
  return out;
}

LatentMode HeaviestLatentMode(const std::vector<LatentPoint>& points, const std::vector<double>& weights,
                              double radius, int max_modes) {
  if (max_modes < 1)
    throw std::invalid_argument("HeaviestLatentMode: max_modes must be >= 1 (got " + std::to_string(max_modes) + ")");
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("HeaviestLatentMode: radius must be > 0 (got " + std::to_string(radius) + ")");
  const double total = CheckedWeightTotal("HeaviestLatentMode", points.size(), "points", weights);
  const int n = static_cast<int>(points.size());
  const std::vector<int> order = HeaviestFirst(weights);
  std::vector<char> assigned(n, 0);
  const double r2 = radius * radius;
  LatentMode best;
  double assigned_weight = 0.0;
  int modes = 0;
  for (int seed : order) {
    if (assigned[seed] || !(weights[seed] > 0.0)) continue;
    if (modes++ == max_modes) break;
    // No mode left can outweigh the best one: stop.
    if (best.weight * total >= total - assigned_weight) break;
    LatentMode mode;
    double w_sum = 0.0;
    for (int i : order) {
      if (assigned[i] || !(weights[i] > 0.0) || (points[i] - points[seed]).squaredNorm() > r2) continue;
      assigned[i] = 1;
      w_sum += weights[i];
      mode.mean += weights[i] * points[i];
      ++mode.num_particles;
    }
    assigned_weight += w_sum;
    mode.mean /= w_sum;
    mode.weight = w_sum / total;
    if (mode.weight > best.weight) best = mode;
  }
  return best;
}

}  // namespace hgpt
