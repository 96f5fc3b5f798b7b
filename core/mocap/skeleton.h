#pragma once
// A joint tree with forward kinematics, shared by the ASF/AMC and BVH
// readers. Units: metres and degrees.
//
// Model. Joint j sits at the start of its bone. With P the parent joint,
//   world_from_j  = world_from_P * pre_rotation_j * Channels_j(frame)
//   position_j    = position_P + world_from_P * (offset_j + t_j(frame))
//   tip_j         = position_j + world_from_j * tip_offset_j
// t_j holds the joint's translation channels (zero for the axes it lacks),
// in the parent's frame; for the root, world_from_P = I and position_P = 0.
// Channels_j composes the joint's rotation channels in the order they are
// listed (BVH: "Zrotation Yrotation Xrotation" gives Rz*Ry*Rx). ASF bones
// carry their `axis` frame C as pre_rotation = C_P^-1 * C_j and list channels
// in the AMC value order with the Acclaim composition (see asf_amc.h); BVH
// joints have pre_rotation = identity.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/eigen_types.h"

namespace hgpt {

enum class ChannelKind { kTx, kTy, kTz, kRx, kRy, kRz };

// Short channel name: "tx" ... "rz" (used in labels such as "lfemur.rx").
std::string_view ChannelName(ChannelKind kind);
// True for kRx, kRy, kRz.
bool IsRotation(ChannelKind kind);

struct Joint {
  std::string name;
  int parent = -1;                      // index of the parent joint, -1 for the root
  Vec3 offset_m = Vec3::Zero();         // from the parent's position, in the parent's frame
  Vec3 tip_offset_m = Vec3::Zero();     // bone end, in this joint's frame
  Mat3 pre_rotation = Mat3::Identity(); // constant rotation before the channels
  std::vector<ChannelKind> channels;    // in frame-vector order
  // Order in which rotation channels compose, e.g. {kRz, kRy, kRx} means
  // Rz*Ry*Rx. Equal to the rotation channels of `channels` for BVH.
  std::vector<ChannelKind> rotation_order;
  int first_channel = 0;                // index of channels[0] in a frame vector
};

// One entry of a frame vector: which joint and which channel.
struct ChannelRef {
  int joint = 0;
  ChannelKind kind = ChannelKind::kRx;
};

// Forward kinematics result for one frame, world frame, metres.
struct SkeletonPose {
  std::vector<Vec3> position_m;     // joint positions (bone starts)
  std::vector<Vec3> tip_m;          // bone ends
  std::vector<Mat3> world_from_joint;
};

class Skeleton {
 public:
  Skeleton() = default;
  // Joints must be ordered parents first; first_channel is recomputed.
  // Throws std::invalid_argument for a malformed joint list (a programming
  // error: the parsers validate input before building one).
  explicit Skeleton(std::vector<Joint> joints, std::string name = {});

  const std::string& name() const { return name_; }
  int NumJoints() const { return static_cast<int>(joints_.size()); }
  const Joint& joint(int i) const { return joints_[i]; }
  const std::vector<Joint>& joints() const { return joints_; }
  // Index of the joint with this name (case-sensitive), or -1.
  int FindJoint(std::string_view name) const;
  // Total number of channels in one frame vector.
  int NumChannels() const { return static_cast<int>(channels_.size()); }
  const std::vector<ChannelRef>& channels() const { return channels_; }
  // "lfemur.rx" style label of channel c.
  std::string ChannelLabel(int c) const;
  // Frame-vector index of joint j's channel of this kind, or -1.
  int ChannelIndex(int joint, ChannelKind kind) const;
  // Joint j's rotation channels (Channels_j) for one frame vector.
  Mat3 ChannelRotation(int joint, const VecX& frame) const;
  // Indices of the children of joint j, in joint order.
  std::vector<int> Children(int joint) const;

  // Metres per length unit of the file the skeleton came from (ASF: what
  // AMC root translations are multiplied by); 1 when not from a file.
  double file_length_unit_m() const { return file_length_unit_m_; }
  void set_file_length_unit_m(double m) { file_length_unit_m_ = m; }
  // Whether the ASF said `angle rad`: the AMC default when it has no header.
  bool file_angles_in_radians() const { return file_angles_in_radians_; }
  void set_file_angles_in_radians(bool r) { file_angles_in_radians_ = r; }

  // World pose of every joint for one frame vector (size NumChannels()).
  SkeletonPose ForwardKinematics(const VecX& frame) const;
  // The same into preallocated storage (no allocation once sized).
  void ForwardKinematics(const VecX& frame, SkeletonPose* pose) const;

 private:
  std::string name_;
  std::vector<Joint> joints_;
  std::vector<ChannelRef> channels_;
  // Per joint: frame-vector index of each rotation_order entry, and of the
  // tx/ty/tz channels (-1 when absent). Precomputed so FK does not search.
  std::vector<std::vector<int>> rotation_index_;
  std::vector<std::array<int, 3>> translation_index_;
  double file_length_unit_m_ = 1.0;
  bool file_angles_in_radians_ = false;
};

// Rotation about one axis by angle_deg (right-handed; a translation kind
// names the same axis).
Mat3 AxisRotation(ChannelKind axis, double angle_deg);

// Product R_order[0](angles[0]) * R_order[1](angles[1]) * ... (degrees).
Mat3 ComposeRotation(const std::vector<ChannelKind>& order, const std::vector<double>& angles_deg);

// Angles (degrees) with R = R_order[0](a0) * R_order[1](a1) * R_order[2](a2)
// for three distinct axes. With `reference_deg`, of the two solutions and
// their 360-degree shifts the one nearest the reference is returned (Euler
// continuity across frames); without it |a1| <= 90. In gimbal lock a0 is
// taken from the reference (or 0) and a2 absorbs the rest.
Vec3 EulerFromRotation(const Mat3& rotation, const std::array<ChannelKind, 3>& order,
                       const Vec3* reference_deg = nullptr);

// A motion: a skeleton and one frame vector per row.
struct Motion {
  Skeleton skeleton;
  MatX frames;          // num_frames x skeleton.NumChannels(), metres and degrees
  double fps = 120.0;   // frames per second
  std::string source;   // file(s) it came from, for messages

  int NumFrames() const { return static_cast<int>(frames.rows()); }
  double DurationS() const { return NumFrames() / fps; }
};

// Same joints (names, parents), channels, rotation orders, offsets, bone
// tips and axes (to 1e-9): frame vectors of one then mean the same pose on
// the other.
bool SameSkeleton(const Skeleton& a, const Skeleton& b);

// Same joints (names, parents), channels, rotation orders and axes (to
// 1e-9), bone offsets free: one body's joint angles then turn the other's
// bones the same way about the same axes (two CMU subjects' ASF files,
// docs/design.md: Subjects). False with *difference (when given) naming
// the first joint that differs and how.
bool SameJointsAndAxes(const Skeleton& a, const Skeleton& b, std::string* difference = nullptr);

// The model's skeleton with another body's bone lengths (docs/design.md:
// Several motions, "Errors that compare across subjects"): every joint of
// `model` keeps its hierarchy, channels, axes and offset direction, and takes
// the length of the offset (and of the bone tip) of the joint of the same
// name in `body`. Joint angles of the model then drive a body of the user's
// proportions. Throws InputError (naming `body_source`) when `body` lacks one
// of the model's joints.
Skeleton WithBoneLengthsOf(const Skeleton& model, const Skeleton& body, const std::string& body_source);

// Keeps every k-th frame so that the rate is close to target_fps (k =
// round(fps / target_fps), at least 1). Returns the new motion; `kept`, when
// given, receives the source index of each kept frame. Throws OptionsError
// when target_fps is not > 0.
Motion Subsample(const Motion& motion, double target_fps, std::vector<int>* kept = nullptr);

}  // namespace hgpt
