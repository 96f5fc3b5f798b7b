#include "core/mocap/skeleton.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/common/error.h"

namespace hgpt {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

int AxisIndex(ChannelKind kind) {
  switch (kind) {
    case ChannelKind::kTx:
    case ChannelKind::kRx:
      return 0;
    case ChannelKind::kTy:
    case ChannelKind::kRy:
      return 1;
    case ChannelKind::kTz:
    case ChannelKind::kRz:
      return 2;
  }
  return 0;
}

// Nearest angle to `reference` that differs from `angle` by a multiple of 360.
double UnwrapNear(double angle, double reference) {
  return angle + 360.0 * std::round((reference - angle) / 360.0);
}

}  // namespace

std::string_view ChannelName(ChannelKind kind) {
  switch (kind) {
    case ChannelKind::kTx: return "tx";
    case ChannelKind::kTy: return "ty";
    case ChannelKind::kTz: return "tz";
    case ChannelKind::kRx: return "rx";
    case ChannelKind::kRy: return "ry";
    case ChannelKind::kRz: return "rz";
  }
  return "?";
}

bool IsRotation(ChannelKind kind) {
  return kind == ChannelKind::kRx || kind == ChannelKind::kRy || kind == ChannelKind::kRz;
}

Mat3 AxisRotation(ChannelKind axis, double angle_deg) {
  const double a = angle_deg * kDegToRad;
  const double c = std::cos(a);
  const double s = std::sin(a);
  Mat3 r;
  switch (AxisIndex(axis)) {
    case 0: r << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: r << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: r << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return r;
}

Mat3 ComposeRotation(const std::vector<ChannelKind>& order, const std::vector<double>& angles_deg) {
  if (order.size() != angles_deg.size()) {
    throw std::invalid_argument("ComposeRotation: " + std::to_string(order.size()) + " axes but " +
                                std::to_string(angles_deg.size()) + " angles");
  }
  Mat3 r = Mat3::Identity();
  for (size_t i = 0; i < order.size(); ++i) r = r * AxisRotation(order[i], angles_deg[i]);
  return r;
}

Vec3 EulerFromRotation(const Mat3& rotation, const std::array<ChannelKind, 3>& order,
                       const Vec3* reference_deg) {
  const int i = AxisIndex(order[0]);
  const int j = AxisIndex(order[1]);
  const int k = AxisIndex(order[2]);
  if (i == j || j == k || i == k) {
    throw std::invalid_argument("EulerFromRotation: the three axes must be distinct");
  }
  // (i, j, k) cyclic (xyz, yzx, zxy) or not decides the signs below.
  const double sign = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const Mat3& m = rotation;
  const double sin_b = std::clamp(sign * m(i, k), -1.0, 1.0);
  const double b = std::asin(sin_b) / kDegToRad;
  const double cos_b = std::sqrt(std::max(0.0, 1.0 - sin_b * sin_b));
  double a;
  if (cos_b > 1e-9) {
    a = std::atan2(-sign * m(j, k), m(k, k)) / kDegToRad;
  } else {
    a = reference_deg ? (*reference_deg)(0) : 0.0;
  }
  // The last angle from the residual rotation: exact whatever a and b are.
  auto last_angle = [&](double a0, double b0) {
    const Mat3 rest = (AxisRotation(order[0], a0) * AxisRotation(order[1], b0)).transpose() * m;
    // rest = R_k(c): its (k+1, k+2) block is [cos -sin; sin cos].
    const int u = (k + 1) % 3;
    const int v = (k + 2) % 3;
    return std::atan2(rest(v, u), rest(u, u)) / kDegToRad;
  };
  Vec3 first(a, b, last_angle(a, b));
  if (!reference_deg) return first;
  const double a2 = a + 180.0;
  const double b2 = 180.0 - b;
  Vec3 second(a2, b2, last_angle(a2, b2));
  for (Vec3* s : {&first, &second}) {
    for (int d = 0; d < 3; ++d) (*s)(d) = UnwrapNear((*s)(d), (*reference_deg)(d));
  }
  return (first - *reference_deg).squaredNorm() <= (second - *reference_deg).squaredNorm() ? first
                                                                                           : second;
}

Skeleton::Skeleton(std::vector<Joint> joints, std::string name)
    : name_(std::move(name)), joints_(std::move(joints)) {
  int next = 0;
  rotation_index_.resize(joints_.size());
  translation_index_.assign(joints_.size(), {-1, -1, -1});
  for (int j = 0; j < NumJoints(); ++j) {
    Joint& joint = joints_[j];
    if (j == 0 ? joint.parent != -1 : (joint.parent < 0 || joint.parent >= j)) {
      throw std::invalid_argument("Skeleton: joint " + std::to_string(j) + " (" + joint.name +
                                  ") must come after its parent, and only joint 0 is a root");
    }
    joint.first_channel = next;
    std::array<bool, 6> seen{};
    int num_rotations = 0;
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const ChannelKind kind = joint.channels[c];
      if (seen[static_cast<int>(kind)]) {
        throw std::invalid_argument("Skeleton: joint " + joint.name + " lists channel " +
                                    std::string(ChannelName(kind)) + " twice");
      }
      seen[static_cast<int>(kind)] = true;
      channels_.push_back({j, kind});
      if (IsRotation(kind)) {
        ++num_rotations;
      } else {
        translation_index_[j][AxisIndex(kind)] = next + static_cast<int>(c);
      }
    }
    if (static_cast<int>(joint.rotation_order.size()) != num_rotations) {
      throw std::invalid_argument("Skeleton: rotation_order of joint " + joint.name +
                                  " must list each rotation channel once");
    }
    for (ChannelKind kind : joint.rotation_order) {
      const auto it = std::find(joint.channels.begin(), joint.channels.end(), kind);
      if (!IsRotation(kind) || it == joint.channels.end()) {
        throw std::invalid_argument("Skeleton: rotation_order of joint " + joint.name +
                                    " names a channel it does not have");
      }
      rotation_index_[j].push_back(next + static_cast<int>(it - joint.channels.begin()));
    }
    next += static_cast<int>(joint.channels.size());
  }
}

int Skeleton::FindJoint(std::string_view name) const {
  for (int j = 0; j < NumJoints(); ++j) {
    if (joints_[j].name == name) return j;
  }
  return -1;
}

std::string Skeleton::ChannelLabel(int c) const {
  const ChannelRef& ref = channels_.at(c);
  return joints_[ref.joint].name + "." + std::string(ChannelName(ref.kind));
}

int Skeleton::ChannelIndex(int joint, ChannelKind kind) const {
  const Joint& j = joints_.at(joint);
  for (size_t c = 0; c < j.channels.size(); ++c) {
    if (j.channels[c] == kind) return j.first_channel + static_cast<int>(c);
  }
  return -1;
}

Mat3 Skeleton::ChannelRotation(int joint, const VecX& frame) const {
  const Joint& j = joints_[joint];
  Mat3 r = Mat3::Identity();
  for (size_t k = 0; k < j.rotation_order.size(); ++k) {
    r = r * AxisRotation(j.rotation_order[k], frame(rotation_index_[joint][k]));
  }
  return r;
}

std::vector<int> Skeleton::Children(int joint) const {
  std::vector<int> children;
  for (int j = joint + 1; j < NumJoints(); ++j) {
    if (joints_[j].parent == joint) children.push_back(j);
  }
  return children;
}

SkeletonPose Skeleton::ForwardKinematics(const VecX& frame) const {
  SkeletonPose pose;
  ForwardKinematics(frame, &pose);
  return pose;
}

void Skeleton::ForwardKinematics(const VecX& frame, SkeletonPose* pose) const {
  if (frame.size() != NumChannels()) {
    throw std::invalid_argument("ForwardKinematics: frame has " + std::to_string(frame.size()) +
                                " values, skeleton has " + std::to_string(NumChannels()) +
                                " channels");
  }
  const size_t n = joints_.size();
  pose->position_m.resize(n);
  pose->tip_m.resize(n);
  pose->world_from_joint.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const Joint& joint = joints_[j];
    Vec3 local = joint.offset_m;
    for (int axis = 0; axis < 3; ++axis) {
      const int c = translation_index_[j][axis];
      if (c >= 0) local(axis) += frame(c);
    }
    const Mat3 rotation = ChannelRotation(static_cast<int>(j), frame);
    if (joint.parent < 0) {
      pose->position_m[j] = local;
      pose->world_from_joint[j] = joint.pre_rotation * rotation;
    } else {
      const Mat3& world_from_parent = pose->world_from_joint[joint.parent];
      pose->position_m[j] = pose->position_m[joint.parent] + world_from_parent * local;
      pose->world_from_joint[j] = world_from_parent * joint.pre_rotation * rotation;
    }
    pose->tip_m[j] = pose->position_m[j] + pose->world_from_joint[j] * joint.tip_offset_m;
  }
}

bool SameJointsAndAxes(const Skeleton& a, const Skeleton& b, std::string* difference) {
  const auto differ = [&](const std::string& what) {
    if (difference) *difference = what;
    return false;
  };
  if (a.NumJoints() != b.NumJoints())
    return differ(std::to_string(a.NumJoints()) + " joints against " + std::to_string(b.NumJoints()));
  for (int j = 0; j < a.NumJoints(); ++j) {
    const Joint& x = a.joint(j);
    const Joint& y = b.joint(j);
    if (x.name != y.name) return differ("joint " + std::to_string(j) + " is " + x.name + " against " + y.name);
    if (x.parent != y.parent) return differ("joint " + x.name + " has another parent");
    if (x.channels != y.channels || x.rotation_order != y.rotation_order)
      return differ("joint " + x.name + " has other channels or another rotation order");
    if ((x.pre_rotation - y.pre_rotation).norm() > 1e-9) return differ("joint " + x.name + " has other axes");
  }
  return true;
}

bool SameSkeleton(const Skeleton& a, const Skeleton& b) {
  if (!SameJointsAndAxes(a, b)) return false;
  for (int j = 0; j < a.NumJoints(); ++j) {
    const Joint& x = a.joint(j);
    const Joint& y = b.joint(j);
    if ((x.offset_m - y.offset_m).norm() > 1e-9 || (x.tip_offset_m - y.tip_offset_m).norm() > 1e-9) return false;
  }
  return true;
}

Skeleton WithBoneLengthsOf(const Skeleton& model, const Skeleton& body, const std::string& body_source) {
  std::vector<Joint> joints = model.joints();
  for (Joint& j : joints) {
    const Joint* other = nullptr;
    for (const Joint& b : body.joints())
      if (b.name == j.name) other = &b;
    if (other == nullptr)
      throw InputError(body_source, "the skeleton has no joint '" + j.name + "' (the model's skeleton has it)");
    const auto rescale = [](const Vec3& direction, double length) {
      const double n = direction.norm();
      return n > 1e-12 ? Vec3(direction * (length / n)) : direction;
    };
    j.offset_m = rescale(j.offset_m, other->offset_m.norm());
    j.tip_offset_m = rescale(j.tip_offset_m, other->tip_offset_m.norm());
  }
  return Skeleton(std::move(joints), model.name() + " with the bone lengths of " + body.name());
}

Motion Subsample(const Motion& motion, double target_fps, std::vector<int>* kept) {
  if (!(target_fps > 0.0) || !std::isfinite(target_fps)) {
    throw OptionsError("target_fps must be > 0 (got " + std::to_string(target_fps) + ")");
  }
  const int step = std::max(1, static_cast<int>(std::lround(motion.fps / target_fps)));
  Motion out;
  out.skeleton = motion.skeleton;
  out.source = motion.source;
  out.fps = motion.fps / step;
  const int n = (motion.NumFrames() + step - 1) / step;
  out.frames.resize(n, motion.frames.cols());
  if (kept) kept->clear();
  for (int i = 0; i < n; ++i) {
    out.frames.row(i) = motion.frames.row(i * step);
    if (kept) kept->push_back(i * step);
  }
  return out;
}

}  // namespace hgpt
