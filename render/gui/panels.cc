#include "render/gui/panels.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "render/camera.h"

namespace hgpt::gui {
namespace {

constexpr ImU32 kPanelBackground = IM_COL32(24, 26, 30, 255);
constexpr ImU32 kGridColor = IM_COL32(70, 74, 82, 255);
constexpr ImU32 kLabelColor = IM_COL32(150, 155, 165, 255);
constexpr ImU32 kTrainingColor = IM_COL32(140, 145, 155, 200);
constexpr ImU32 kEstimateColor = IM_COL32(255, 60, 60, 255);
constexpr ImU32 kTruthColor = IM_COL32(80, 230, 90, 255);
constexpr ImU32 kModeColor = IM_COL32(70, 210, 230, 255);

ImU32 ParticleColor(double relative_weight) {
  const double a = std::clamp(0.25 + 0.75 * relative_weight, 0.25, 1.0);
  return IM_COL32(255, 165, 40, static_cast<int>(255 * a));
}

float ParticleRadius(double relative_weight) {
  return static_cast<float>(std::clamp(1.5 + 2.5 * std::sqrt(std::max(relative_weight, 0.0)), 1.5, 7.0));
}

// Reserves the box at the cursor, paints its background and returns its corners.
void BeginBox(ImVec2 size, ImVec2* p0, ImVec2* p1) {
  *p0 = ImGui::GetCursorScreenPos();
  size.x = std::max(size.x, 16.0f);
  size.y = std::max(size.y, 16.0f);
  *p1 = ImVec2(p0->x + size.x, p0->y + size.y);
  ImGui::InvisibleButton("##box", size);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(*p0, *p1, kPanelBackground);
  dl->PushClipRect(*p0, *p1, true);
}

void EndBox() { ImGui::GetWindowDrawList()->PopClipRect(); }

void Cross(ImDrawList* dl, ImVec2 c, float r, ImU32 color, float thickness) {
  dl->AddLine(ImVec2(c.x - r, c.y - r), ImVec2(c.x + r, c.y + r), color, thickness);
  dl->AddLine(ImVec2(c.x - r, c.y + r), ImVec2(c.x + r, c.y - r), color, thickness);
}

}  // namespace

LatentProjection::LatentProjection(const MatX& training_latent, LatentAxes axes) {
  if (training_latent.rows() == 0 || training_latent.cols() != 3) return;
  mean_ = training_latent.colwise().mean().transpose();
  basis_.setZero();
  switch (axes) {
    case LatentAxes::k12: basis_(0, 0) = 1.0; basis_(1, 1) = 1.0; break;
    case LatentAxes::k13: basis_(0, 0) = 1.0; basis_(1, 2) = 1.0; break;
    case LatentAxes::k23: basis_(0, 1) = 1.0; basis_(1, 2) = 1.0; break;
    case LatentAxes::kPca: {
      const MatX centred = training_latent.rowwise() - mean_.transpose();
      const Mat3 covariance = centred.transpose() * centred / std::max<double>(1.0, training_latent.rows());
      const Eigen::SelfAdjointEigenSolver<Mat3> eig(covariance);  // eigenvalues ascending
      basis_.row(0) = eig.eigenvectors().col(2).transpose();
      basis_.row(1) = eig.eigenvectors().col(1).transpose();
      break;
    }
  }
}

void DrawLatentPlot(const LatentProjection& projection, const LatentPlotInput& in, ImVec2 size) {
  ImVec2 p0, p1;
  BeginBox(size, &p0, &p1);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  if (in.training_latent == nullptr || in.training_latent->rows() == 0) {
    EndBox();
    return;
  }
  const MatX& latent = *in.training_latent;
  const int n = static_cast<int>(latent.rows());
  std::vector<Vec2> train(n);
  Vec2 lo = Vec2::Constant(1e300), hi = Vec2::Constant(-1e300);
  for (int i = 0; i < n; ++i) {
    train[i] = projection.Project(latent.row(i).transpose());
    lo = lo.cwiseMin(train[i]);
    hi = hi.cwiseMax(train[i]);
  }
  const Vec2 centre = 0.5 * (lo + hi);
  const double extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-9}) * 1.15;
  const double scale = std::min(p1.x - p0.x, p1.y - p0.y) / extent;  // equal axes
  const ImVec2 mid((p0.x + p1.x) * 0.5f, (p0.y + p1.y) * 0.5f);
  auto to_screen = [&](const Vec2& q) {
    return ImVec2(mid.x + static_cast<float>((q.x() - centre.x()) * scale),
                  mid.y - static_cast<float>((q.y() - centre.y()) * scale));
  };
  dl->AddLine(ImVec2(p0.x, to_screen(Vec2(0, 0)).y), ImVec2(p1.x, to_screen(Vec2(0, 0)).y), kGridColor);
  dl->AddLine(ImVec2(to_screen(Vec2(0, 0)).x, p0.y), ImVec2(to_screen(Vec2(0, 0)).x, p1.y), kGridColor);

  std::vector<int> starts = in.sequence_starts;
  if (starts.empty() || starts.front() != 0) starts.insert(starts.begin(), 0);
  starts.push_back(n);
  for (size_t s = 0; s + 1 < starts.size(); ++s) {
    std::vector<ImVec2> line;
    for (int i = starts[s]; i < std::min(starts[s + 1], n); ++i) line.push_back(to_screen(train[i]));
    if (line.size() >= 2) dl->AddPolyline(line.data(), static_cast<int>(line.size()), kTrainingColor, 0, 1.5f);
    if (!line.empty()) dl->AddCircleFilled(line.front(), 3.0f, kTrainingColor);
  }
  if (in.particles != nullptr) {
    const size_t m = in.particles->size();
    for (size_t i = 0; i < m; ++i) {
      const double w = (in.weights != nullptr && in.weights->size() == m) ? (*in.weights)[i] * m : 1.0;
      dl->AddCircleFilled(to_screen(projection.Project((*in.particles)[i])), ParticleRadius(w), ParticleColor(w));
    }
  }
  if (in.nearest_training) dl->AddCircle(to_screen(projection.Project(*in.nearest_training)), 6.0f, kTruthColor, 0, 1.5f);
  if (in.estimate) Cross(dl, to_screen(projection.Project(*in.estimate)), 6.0f, kEstimateColor, 2.5f);
  EndBox();
}

void DrawViewMap(const ViewMapInput& in, ImVec2 size) {
  ImVec2 p0, p1;
  BeginBox(size, &p0, &p1);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float margin_left = 30.0f, margin_bottom = 16.0f;
  const ImVec2 q0(p0.x + margin_left, p0.y + 4.0f);
  const ImVec2 q1(p1.x - 18.0f, p1.y - margin_bottom);
  auto to_screen = [&](const ViewAngles& v) {
    const double t = WrapDeg360(v.theta_deg) / 360.0;
    const double f = (90.0 - std::clamp(v.phi_deg, -90.0, 90.0)) / 180.0;
    return ImVec2(q0.x + static_cast<float>(t * (q1.x - q0.x)), q0.y + static_cast<float>(f * (q1.y - q0.y)));
  };
  char label[16];
  for (int t = 0; t <= 360; t += 45) {
    const float x = to_screen({static_cast<double>(t == 360 ? 359.999 : t), 0.0}).x;
    dl->AddLine(ImVec2(x, q0.y), ImVec2(x, q1.y), kGridColor);
    std::snprintf(label, sizeof(label), "%d", t);
    dl->AddText(ImVec2(x - (t >= 100 ? 12.0f : 6.0f), q1.y + 1.0f), kLabelColor, label);
  }
  for (int f = -90; f <= 90; f += 30) {
    const float y = to_screen({0.0, static_cast<double>(f)}).y;
    dl->AddLine(ImVec2(q0.x, y), ImVec2(q1.x, y), f == 0 ? kLabelColor : kGridColor);
    std::snprintf(label, sizeof(label), "%d", f);
    dl->AddText(ImVec2(p0.x + 2.0f, y - 7.0f), kLabelColor, label);
  }
  if (in.model_views != nullptr)
    for (const ViewAngles& v : *in.model_views) dl->AddCircleFilled(to_screen(v), 3.0f, kTrainingColor);
  if (in.particles != nullptr) {
    const size_t m = in.particles->size();
    for (size_t i = 0; i < m; ++i) {
      const double w = (in.weights != nullptr && in.weights->size() == m) ? (*in.weights)[i] * m : 1.0;
      dl->AddCircleFilled(to_screen((*in.particles)[i]), ParticleRadius(w), ParticleColor(w));
    }
  }
  if (in.truth) dl->AddCircle(to_screen(*in.truth), 8.0f, kTruthColor, 0, 2.0f);
  if (in.modes != nullptr) {
    // Spread in degrees as a circle at the map's theta scale (this Dear ImGui has no ellipse).
    const float px_per_deg = (q1.x - q0.x) / 360.0f;
    for (const ViewMode& m : *in.modes) {
      const ImVec2 c = to_screen(m.view);
      const float r = static_cast<float>(std::max(2.0, m.spread_deg));
      dl->AddCircle(c, std::max(4.0f, r * px_per_deg), kModeColor, 0, 1.5f);
      std::snprintf(label, sizeof(label), "%.0f%%", 100.0 * m.weight);
      dl->AddText(ImVec2(c.x + 6.0f, c.y + 4.0f), kModeColor, label);
    }
  }
  if (in.estimate) {
    const ImVec2 c = to_screen(*in.estimate);
    Cross(dl, c, 7.0f, kEstimateColor, 2.5f);
    std::snprintf(label, sizeof(label), "%.0f,%.0f", in.estimate->theta_deg, in.estimate->phi_deg);
    dl->AddText(ImVec2(c.x + 9.0f, c.y - 16.0f), kEstimateColor, label);
  }
  EndBox();
}

void DrawBodyOrbit(const BodyDrawList& body, OrbitView* view, ImVec2 size, bool interactive) {
  ImVec2 p0, p1;
  BeginBox(size, &p0, &p1);
  if (interactive && ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    const ImVec2 d = ImGui::GetIO().MouseDelta;
    view->azimuth_deg = WrapDeg360(view->azimuth_deg - 0.5 * d.x);
    view->elevation_deg = std::clamp(view->elevation_deg + 0.5 * d.y, -80.0, 85.0);
  }
  if (interactive && ImGui::IsItemHovered() && ImGui::GetIO().MouseWheel != 0.0f)
    view->distance_m = std::clamp(view->distance_m * std::pow(0.9, ImGui::GetIO().MouseWheel), 1.0, 20.0);

  ImDrawList* dl = ImGui::GetWindowDrawList();
  const int w = static_cast<int>(p1.x - p0.x), h = static_cast<int>(p1.y - p0.y);
  double ground_y = -0.95;
  if (!body.capsules.empty()) {
    ground_y = 1e300;
    for (const Capsule& c : body.capsules) ground_y = std::min({ground_y, c.a_m.y() - c.radius_m, c.b_m.y() - c.radius_m});
  }
  const Vec3 target(0.0, 0.5 * ground_y + 0.1, 0.0);
  const double az = view->azimuth_deg * M_PI / 180.0, el = view->elevation_deg * M_PI / 180.0;
  const Vec3 eye = target + view->distance_m * Vec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  const Camera cam = MakeLookAtCamera(eye, target, std::max(w, 1), std::max(h, 1), view->vertical_fov_deg);
  auto screen = [&](const Vec2& px) { return ImVec2(p0.x + static_cast<float>(px.x()), p0.y + static_cast<float>(px.y())); };

  for (int i = -4; i <= 4; ++i) {  // ground grid, 0.5 m
    const double s = 0.5 * i;
    Vec2 a, b;
    if (cam.ProjectIfInFront(Vec3(s, ground_y, -2.0), &a) && cam.ProjectIfInFront(Vec3(s, ground_y, 2.0), &b))
      dl->AddLine(screen(a), screen(b), kGridColor);
    if (cam.ProjectIfInFront(Vec3(-2.0, ground_y, s), &a) && cam.ProjectIfInFront(Vec3(2.0, ground_y, s), &b))
      dl->AddLine(screen(a), screen(b), kGridColor);
  }
  Vec2 a, b;  // facing direction (+Z) on the ground
  if (cam.ProjectIfInFront(Vec3(0, ground_y, 0), &a) && cam.ProjectIfInFront(Vec3(0, ground_y, 0.6), &b))
    dl->AddLine(screen(a), screen(b), kTruthColor, 2.0f);

  struct Item {
    double depth;
    int capsule;  // -1: sphere
    int index;
  };
  std::vector<Item> items;
  for (size_t i = 0; i < body.capsules.size(); ++i) {
    const Capsule& c = body.capsules[i];
    items.push_back({cam.Depth(0.5 * (c.a_m + c.b_m)), 1, static_cast<int>(i)});
  }
  for (size_t i = 0; i < body.spheres.size(); ++i)
    items.push_back({cam.Depth(body.spheres[i].centre_m) - 1e-3, -1, static_cast<int>(i)});
  std::sort(items.begin(), items.end(), [](const Item& x, const Item& y) { return x.depth > y.depth; });
  auto color = [](const ColorRgb& c, double shade) {
    return IM_COL32(static_cast<int>(255 * std::clamp(c.r * shade, 0.0, 1.0)),
                    static_cast<int>(255 * std::clamp(c.g * shade, 0.0, 1.0)),
                    static_cast<int>(255 * std::clamp(c.b * shade, 0.0, 1.0)), 255);
  };
  for (const Item& it : items) {
    if (it.depth < cam.near_m) continue;
    const double shade = std::clamp(1.15 - 0.08 * (it.depth - view->distance_m), 0.6, 1.2);
    if (it.capsule > 0) {
      const Capsule& c = body.capsules[it.index];
      if (!cam.ProjectIfInFront(c.a_m, &a) || !cam.ProjectIfInFront(c.b_m, &b)) continue;
      const float thick = static_cast<float>(std::clamp(2.0 * c.radius_m * cam.focal_px / it.depth, 2.0, 40.0));
      dl->AddLine(screen(a), screen(b), color(c.color, shade), thick);
      dl->AddCircleFilled(screen(a), 0.5f * thick, color(c.color, shade));
      dl->AddCircleFilled(screen(b), 0.5f * thick, color(c.color, shade));
    } else {
      const Sphere& s = body.spheres[it.index];
      if (!cam.ProjectIfInFront(s.centre_m, &a)) continue;
      const float r = static_cast<float>(std::clamp(s.radius_m * cam.focal_px / it.depth, 1.5, 60.0));
      dl->AddCircleFilled(screen(a), r, color(s.color, shade), 24);
    }
  }
  EndBox();
}

}  // namespace hgpt::gui
