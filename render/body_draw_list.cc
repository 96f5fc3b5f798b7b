#include "render/body_draw_list.h"
#include "core/common/check_option.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/common/error.h"

namespace hgpt {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool Contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

bool HasName(const BodyTopology& topology, const std::string& name) {
  return std::find(topology.name.begin(), topology.name.end(), name) != topology.name.end();
}

bool IsHead(const std::string& lower_name) {
  return lower_name == "head" || lower_name == "head_end" || lower_name == "headtop";
}

}  // namespace

void BodyDrawList::Validate() const {
  for (size_t i = 0; i < capsules.size(); ++i) {
    const Capsule& c = capsules[i];
    if (!c.a_m.allFinite() || !c.b_m.allFinite() || !(c.radius_m > 0.0) || !std::isfinite(c.radius_m))
      throw std::invalid_argument("BodyDrawList: capsule " + std::to_string(i) +
                                  " has a non-finite end or a radius <= 0 (radius " +
                                  std::to_string(c.radius_m) + ")");
  }
  for (size_t i = 0; i < spheres.size(); ++i) {
    const Sphere& s = spheres[i];
    if (!s.centre_m.allFinite() || !(s.radius_m > 0.0) || !std::isfinite(s.radius_m))
      throw std::invalid_argument("BodyDrawList: sphere " + std::to_string(i) +
                                  " has a non-finite centre or a radius <= 0 (radius " +
                                  std::to_string(s.radius_m) + ")");
  }
}

BodyTopology TopologyFromSkeleton(const Skeleton& skeleton) {
  BodyTopology topology;
  for (const Joint& joint : skeleton.joints()) {
    topology.parent.push_back(joint.parent);
    topology.name.push_back(joint.name);
  }
  return topology;
}

BodySide SideOfJoint(const BodyTopology& topology, int j) {
  const std::string& name = topology.name.at(j);
  const std::string lower = Lower(name);
  if (lower.rfind("left", 0) == 0) return BodySide::kLeft;
  if (lower.rfind("right", 0) == 0) return BodySide::kRight;
  if (name.size() > 1) {
    const std::string rest = name.substr(1);
    if ((name[0] == 'l' && HasName(topology, "r" + rest)) || (name[0] == 'L' && HasName(topology, "R" + rest)))
      return BodySide::kLeft;
    if ((name[0] == 'r' && HasName(topology, "l" + rest)) || (name[0] == 'R' && HasName(topology, "L" + rest)))
      return BodySide::kRight;
  }
  return BodySide::kCentre;
}

double DefaultBoneRadius(const std::string& joint_name) {
  const std::string n = Lower(joint_name);
  // Order matters: "forearm" before "arm", "upleg" before "leg", "hipjoint" before "hip".
  if (Contains(n, "thumb")) return 0.015;
  if (Contains(n, "finger") || Contains(n, "hand") || Contains(n, "wrist")) return 0.03;
  if (Contains(n, "head")) return 0.05;
  if (Contains(n, "neck")) return 0.05;
  if (Contains(n, "clavicle") || Contains(n, "shoulder") || Contains(n, "collar")) return 0.05;
  if (Contains(n, "forearm") || Contains(n, "radius") || Contains(n, "elbow")) return 0.037;
  if (Contains(n, "humerus") || Contains(n, "arm")) return 0.045;
  if (Contains(n, "hipjoint")) return 0.075;
  if (Contains(n, "femur") || Contains(n, "upleg") || Contains(n, "thigh")) return 0.07;
  if (Contains(n, "tibia") || Contains(n, "leg") || Contains(n, "shin") || Contains(n, "knee"))
    return 0.05;
  if (Contains(n, "toe")) return 0.035;
  if (Contains(n, "foot") || Contains(n, "ankle")) return 0.045;
  if (Contains(n, "back") || Contains(n, "thorax") || Contains(n, "spine") || Contains(n, "chest"))
    return 0.11;
  if (Contains(n, "root") || Contains(n, "hips") || Contains(n, "pelvis")) return 0.1;
  return 0.04;
}

bool BodyStyleOptions::Check(std::string* error) const {
  const OptionFailure fail(error, "BodyStyleOptions: ");
  if (!(radius_scale > 0.0)) return fail("radius_scale must be > 0 (got " + std::to_string(radius_scale) + ")");
  if (!(head_radius_m > 0.0))
    return fail("head_radius_m must be > 0 (got " + std::to_string(head_radius_m) + ")");
  if (!(joint_radius_factor >= 0.0))
    return fail("joint_radius_factor must be >= 0 (got " + std::to_string(joint_radius_factor) + ")");
  if (!(min_bone_length_m >= 0.0))
    return fail("min_bone_length_m must be >= 0 (got " + std::to_string(min_bone_length_m) + ")");
  return true;
}

BodyDrawList BuildBodyDrawList(const SkeletonPose& pose, const BodyTopology& topology,
                               const BodyStyleOptions& style) {
  ThrowIfInvalid(style);
  const size_t n = topology.parent.size();
  if (topology.name.size() != n || pose.position_m.size() != n || pose.tip_m.size() != n)
    throw std::invalid_argument("BuildBodyDrawList: the topology has " + std::to_string(n) +
                                " parents and " + std::to_string(topology.name.size()) +
                                " names but the pose " + std::to_string(pose.position_m.size()) +
                                " positions and " + std::to_string(pose.tip_m.size()) + " tips");
  for (size_t j = 0; j < n; ++j) {
    const int p = topology.parent[j];
    if (p >= static_cast<int>(j) || p < -1)
      throw std::invalid_argument("BuildBodyDrawList: joint " + std::to_string(j) + " has parent " +
                                  std::to_string(p) + "; parents must come first");
  }

  BodyDrawList list;
  std::vector<double> radius(n);
  std::vector<bool> has_bone(n, false);
  for (size_t j = 0; j < n; ++j) {
    radius[j] = style.radius_scale * DefaultBoneRadius(topology.name[j]);
    const Vec3& a = pose.position_m[j];
    const Vec3& b = pose.tip_m[j];
    const double length = (b - a).norm();
    if (length <= style.min_bone_length_m) continue;
    has_bone[j] = true;
    const BodySide side = SideOfJoint(topology, static_cast<int>(j));
    const ColorRgb color = side == BodySide::kLeft    ? style.left_color
                           : side == BodySide::kRight ? style.right_color
                                                      : style.centre_color;
    if (IsHead(Lower(topology.name[j]))) {
      // The head sphere's top is the head tip (the tracked head point); the
      // bone stops at its centre so its cap does not poke out above.
      const double r = style.head_radius_m * style.radius_scale;
      const Vec3 centre = b - r * (b - a) / length;
      list.spheres.push_back({centre, r, style.centre_color});
      if (length > r) list.capsules.push_back({a, centre, radius[j], color});
      else has_bone[j] = false;
    } else {
      list.capsules.push_back({a, b, radius[j], color});
    }
  }
  if (style.joint_radius_factor > 0.0) {
    for (size_t j = 0; j < n; ++j) {
      // A joint sits between its own bone and its parent's; size the ball to
      // the thinner of the two so it does not bulge.
      double r = has_bone[j] ? radius[j] : 0.0;
      const int p = topology.parent[j];
      if (p >= 0 && has_bone[p]) r = r > 0.0 ? std::min(r, radius[p]) : radius[p];
      if (r <= 0.0) continue;
      // Spine and neck joints are flush and in the body colour: bulging
      // yellow bands every few centimetres along CMU's short spine bones
      // hid the torso's shape.
      const bool centre = SideOfJoint(topology, static_cast<int>(j)) == BodySide::kCentre;
      if (centre)
        list.spheres.push_back({pose.position_m[j], r, style.centre_color});
      else
        list.spheres.push_back({pose.position_m[j], style.joint_radius_factor * r, style.joint_color});
    }
  }
  return list;
}

}  // namespace hgpt
