#include "core/mocap/asf_amc.h"

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/common/error.h"
#include "core/common/input_limits.h"
#include "core/mocap/text_lines.h"

namespace hgpt {
namespace {

using mocap_internal::Lower;
using mocap_internal::ParseNumber;
using mocap_internal::Quote;
using mocap_internal::SplitLines;
using mocap_internal::TextLine;

constexpr double kInchM = 0.0254;
constexpr double kRadToDeg = 180.0 / M_PI;

struct AsfBone {
  int64_t line = 0;  // line of `begin`
  std::string name;
  std::optional<Vec3> direction;
  std::optional<double> length;
  std::optional<Vec3> axis;  // angles, file unit
  std::string axis_order;    // e.g. "XYZ"
  std::vector<ChannelKind> dof;
  int num_limits = 0;
  int64_t dof_line = 0;
};

std::optional<ChannelKind> ChannelFromAsf(std::string_view token) {
  const std::string t = Lower(token);
  if (t == "tx") return ChannelKind::kTx;
  if (t == "ty") return ChannelKind::kTy;
  if (t == "tz") return ChannelKind::kTz;
  if (t == "rx") return ChannelKind::kRx;
  if (t == "ry") return ChannelKind::kRy;
  if (t == "rz") return ChannelKind::kRz;
  return std::nullopt;
}

ChannelKind RotationAxis(char c) {
  switch (c) {
    case 'X': case 'x': return ChannelKind::kRx;
    case 'Y': case 'y': return ChannelKind::kRy;
    default: return ChannelKind::kRz;
  }
}

// Axis order such as "XYZ": three distinct letters of X, Y, Z.
bool ValidAxisOrder(std::string_view s) {
  if (s.size() != 3) return false;
  std::array<bool, 3> seen{};
  for (char c : s) {
    const char u = (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
    if (u < 'X' || u > 'Z' || seen[u - 'X']) return false;
    seen[u - 'X'] = true;
  }
  return true;
}

// Acclaim composes in the listed order, the first listed applied first to a
// vector: "XYZ" gives Rz * Ry * Rx (the same rule as dof "rx ry rz"; checked
// against the cgspeed BVH conversion in tests/core/mocap/asf_amc_test.cc).
Mat3 AxisFrame(const Vec3& angles_deg, std::string_view order) {
  Mat3 c = Mat3::Identity();
  for (char axis : order) {
    const ChannelKind kind = RotationAxis(axis);
    const int index = kind == ChannelKind::kRx ? 0 : kind == ChannelKind::kRy ? 1 : 2;
    c = AxisRotation(kind, angles_deg(index)) * c;
  }
  return c;
}

// Rotation channels of a dof/order list, reversed: the Acclaim composition.
std::vector<ChannelKind> AcclaimRotationOrder(const std::vector<ChannelKind>& channels) {
  std::vector<ChannelKind> order;
  for (auto it = channels.rbegin(); it != channels.rend(); ++it) {
    if (IsRotation(*it)) order.push_back(*it);
  }
  return order;
}

Vec3 ParseVec3(const TextLine& line, size_t first, const std::string& path, std::string_view what) {
  if (line.tokens.size() < first + 3) {
    throw InputError(path, line.number, std::string(what) + " needs 3 numbers, got " +
                                            std::to_string(line.tokens.size() - first));
  }
  Vec3 v;
  for (int i = 0; i < 3; ++i) v(i) = ParseNumber(line.tokens[first + i], path, line.number, what);
  return v;
}

void ExpectCount(const TextLine& line, size_t count, const std::string& path, std::string_view what) {
  if (line.tokens.size() != count) {
    throw InputError(path, line.number, std::string(what) + " needs " + std::to_string(count - 1) +
                                            " value(s), got " +
                                            std::to_string(line.tokens.size() - 1));
  }
}

// Counts `limits` entries "(min max)" on a line (an entry may be split over
// tokens); infinite bounds are legal in ASF.
int CountLimits(const TextLine& line, size_t first, const std::string& path) {
  std::string joined;
  for (size_t i = first; i < line.tokens.size(); ++i) joined += std::string(line.tokens[i]) + " ";
  int count = 0;
  size_t pos = 0;
  while (true) {
    pos = joined.find_first_not_of(' ', pos);
    if (pos == std::string::npos) break;
    if (joined[pos] != '(') throw InputError(path, line.number, "limits: expected '(', got " + Quote(joined.substr(pos)));
    const size_t close = joined.find(')', pos);
    if (close == std::string::npos) throw InputError(path, line.number, "limits: missing ')'");
    const auto inner = SplitLines(std::string_view(joined).substr(pos + 1, close - pos - 1), path, 0);
    if (inner.size() != 1 || inner[0].tokens.size() != 2) {
      throw InputError(path, line.number, "limits: expected (min max)");
    }
    for (std::string_view t : inner[0].tokens) ParseNumber(t, path, line.number, "limits", true);
    ++count;
    pos = close + 1;
  }
  if (count == 0) throw InputError(path, line.number, "limits: expected (min max) entries");
  return count;
}

}  // namespace

Skeleton ReadAsf(const std::string& path) { return ParseAsf(mocap_internal::ReadTextFile(path), path); }

Skeleton ParseAsf(const std::string& text, const std::string& path) {
  const std::vector<TextLine> lines = SplitLines(text, path, '#');
  if (lines.empty()) throw InputError(path, "empty file: no ASF keywords");

  enum class Section { kNone, kVersion, kName, kUnits, kDocumentation, kRoot, kBonedata, kHierarchy, kSkin };
  Section section = Section::kNone;
  std::string name;
  double length_unit = 1.0;
  bool radians = false;
  std::vector<ChannelKind> root_order;
  std::string root_axis = "XYZ";
  Vec3 root_position = Vec3::Zero();
  Vec3 root_orientation = Vec3::Zero();
  bool have_root = false;
  std::vector<AsfBone> bones;
  std::unordered_map<std::string, int> bone_index;
  std::optional<AsfBone> open_bone;
  bool seen_bonedata = false;
  enum class HierarchyState { kBeforeBegin, kOpen, kClosed };
  HierarchyState hierarchy = HierarchyState::kBeforeBegin;
  bool seen_hierarchy = false;
  std::vector<int> parent_of;                           // bone -> parent bone (-1 root, -2 unset)
  std::unordered_map<int, std::vector<int>> children;   // -1 = root
  int64_t last_line = lines.back().number;

  auto close_bone_check = [&](const TextLine& line) {
    if (open_bone) {
      throw InputError(path, line.number, "bone " + Quote(open_bone->name) + " (begun on line " +
                                              std::to_string(open_bone->line) + ") has no 'end'");
    }
  };

  for (const TextLine& line : lines) {
    const std::string_view key = line.tokens[0];
    if (key.front() == ':') {
      close_bone_check(line);
      if (section == Section::kHierarchy && hierarchy == HierarchyState::kOpen) {
        throw InputError(path, line.number, ":hierarchy has no 'end'");
      }
      const std::string k = Lower(key);
      if (k == ":version") {
        section = Section::kVersion;
      } else if (k == ":name") {
        section = Section::kName;
        if (line.tokens.size() >= 2) name = std::string(line.tokens[1]);
      } else if (k == ":units") {
        section = Section::kUnits;
      } else if (k == ":documentation") {
        section = Section::kDocumentation;
      } else if (k == ":root") {
        section = Section::kRoot;
        have_root = true;
      } else if (k == ":bonedata") {
        section = Section::kBonedata;
        seen_bonedata = true;
      } else if (k == ":hierarchy") {
        section = Section::kHierarchy;
        seen_hierarchy = true;
      } else if (k == ":skin") {
        section = Section::kSkin;
      } else {
        throw InputError(path, line.number, (section == Section::kNone ? "not an ASF file: unknown keyword "
                                                                        : "unknown ASF keyword ") + Quote(key));
      }
      if (line.tokens.size() > 1 && section != Section::kName && section != Section::kVersion &&
          section != Section::kDocumentation && section != Section::kSkin) {
        throw InputError(path, line.number, "unexpected text after " + std::string(key));
      }
      continue;
    }
    const std::string k = Lower(key);
    switch (section) {
      case Section::kNone:
        throw InputError(path, line.number,
                         "not an ASF file: expected a ':' keyword, got " + Quote(key));
      case Section::kVersion:
      case Section::kName:
      case Section::kDocumentation:
      case Section::kSkin:
        break;  // free text
      case Section::kUnits:
        if (k == "mass") {
          ExpectCount(line, 2, path, "mass");
          ParseNumber(line.tokens[1], path, line.number, "mass");
        } else if (k == "length") {
          ExpectCount(line, 2, path, "length");
          length_unit = ParseNumber(line.tokens[1], path, line.number, "length");
          if (!(length_unit > 0.0)) throw InputError(path, line.number, "length unit must be > 0");
        } else if (k == "angle") {
          ExpectCount(line, 2, path, "angle");
          const std::string unit = Lower(line.tokens[1]);
          if (unit == "deg") {
            radians = false;
          } else if (unit == "rad") {
            radians = true;
          } else {
            throw InputError(path, line.number, "angle unit must be deg or rad, got " + Quote(unit));
          }
        } else {
          throw InputError(path, line.number, "unknown :units entry " + Quote(key));
        }
        break;
      case Section::kRoot:
        if (k == "order") {
          root_order.clear();
          for (size_t i = 1; i < line.tokens.size(); ++i) {
            const auto c = ChannelFromAsf(line.tokens[i]);
            if (!c) throw InputError(path, line.number, "root order: unknown channel " + Quote(line.tokens[i]));
            for (ChannelKind seen : root_order) {
              if (seen == *c) throw InputError(path, line.number, "root order lists " + Quote(line.tokens[i]) + " twice");
            }
            root_order.push_back(*c);
          }
        } else if (k == "axis") {
          ExpectCount(line, 2, path, "root axis");
          if (!ValidAxisOrder(line.tokens[1])) {
            throw InputError(path, line.number, "root axis must be an order like XYZ, got " + Quote(line.tokens[1]));
          }
          root_axis = std::string(line.tokens[1]);
        } else if (k == "position") {
          ExpectCount(line, 4, path, "root position");
          root_position = ParseVec3(line, 1, path, "root position");
        } else if (k == "orientation") {
          ExpectCount(line, 4, path, "root orientation");
          root_orientation = ParseVec3(line, 1, path, "root orientation");
        } else {
          throw InputError(path, line.number, "unknown :root entry " + Quote(key));
        }
        break;
      case Section::kBonedata: {
        if (k == "begin") {
          close_bone_check(line);
          ExpectCount(line, 1, path, "begin");
          open_bone = AsfBone{};
          open_bone->line = line.number;
          break;
        }
        if (!open_bone) {
          throw InputError(path, line.number, "expected 'begin' of a bone, got " + Quote(key));
        }
        AsfBone& bone = *open_bone;
        if (key.front() == '(') {
          if (bone.num_limits == 0) throw InputError(path, line.number, "limits entry without 'limits'");
          bone.num_limits += CountLimits(line, 0, path);
        } else if (k == "id") {
          ExpectCount(line, 2, path, "id");
        } else if (k == "name") {
          ExpectCount(line, 2, path, "name");
          bone.name = std::string(line.tokens[1]);
        } else if (k == "direction") {
          ExpectCount(line, 4, path, "direction");
          bone.direction = ParseVec3(line, 1, path, "direction");
        } else if (k == "length") {
          ExpectCount(line, 2, path, "length");
          bone.length = ParseNumber(line.tokens[1], path, line.number, "length");
          if (*bone.length < 0.0) throw InputError(path, line.number, "length must be >= 0");
        } else if (k == "axis") {
          ExpectCount(line, 5, path, "axis");
          bone.axis = ParseVec3(line, 1, path, "axis");
          if (!ValidAxisOrder(line.tokens[4])) {
            throw InputError(path, line.number, "axis order must be like XYZ, got " + Quote(line.tokens[4]));
          }
          bone.axis_order = std::string(line.tokens[4]);
        } else if (k == "dof") {
          bone.dof.clear();
          bone.dof_line = line.number;
          for (size_t i = 1; i < line.tokens.size(); ++i) {
            const auto c = ChannelFromAsf(line.tokens[i]);
            if (!c) {
              throw InputError(path, line.number, "dof: unsupported channel " + Quote(line.tokens[i]) +
                                                      " (supported: rx ry rz tx ty tz)");
            }
            for (ChannelKind seen : bone.dof) {
              if (seen == *c) throw InputError(path, line.number, "dof lists " + Quote(line.tokens[i]) + " twice");
            }
            bone.dof.push_back(*c);
          }
        } else if (k == "limits") {
          bone.num_limits = CountLimits(line, 1, path);
        } else if (k == "bodymass" || k == "cofmass") {
          ExpectCount(line, 2, path, k);
          ParseNumber(line.tokens[1], path, line.number, k);
        } else if (k == "end") {
          ExpectCount(line, 1, path, "end");
          if (bone.name.empty()) throw InputError(path, line.number, "bone has no name");
          if (!bone.direction) throw InputError(path, line.number, "bone " + Quote(bone.name) + " has no direction");
          if (!bone.length) throw InputError(path, line.number, "bone " + Quote(bone.name) + " has no length");
          if (!bone.axis) throw InputError(path, line.number, "bone " + Quote(bone.name) + " has no axis");
          if (bone.num_limits != 0 && bone.num_limits != static_cast<int>(bone.dof.size())) {
            throw InputError(path, line.number, "bone " + Quote(bone.name) + " has " +
                                                    std::to_string(bone.num_limits) + " limits for " +
                                                    std::to_string(bone.dof.size()) + " dof");
          }
          if (Lower(bone.name) == "root" || bone_index.count(bone.name)) {
            throw InputError(path, line.number, "bone name " + Quote(bone.name) + " is used twice");
          }
          bone_index[bone.name] = static_cast<int>(bones.size());
          bones.push_back(std::move(bone));
          open_bone.reset();
        } else {
          throw InputError(path, line.number, "unknown bone entry " + Quote(key));
        }
        break;
      }
      case Section::kHierarchy: {
        if (hierarchy == HierarchyState::kBeforeBegin) {
          if (k != "begin" || line.tokens.size() != 1) {
            throw InputError(path, line.number, ":hierarchy: expected 'begin', got " + Quote(key));
          }
          hierarchy = HierarchyState::kOpen;
          parent_of.assign(bones.size(), -2);
          break;
        }
        if (hierarchy == HierarchyState::kClosed) {
          throw InputError(path, line.number, "text after the end of :hierarchy: " + Quote(key));
        }
        if (k == "end" && line.tokens.size() == 1) {
          hierarchy = HierarchyState::kClosed;
          break;
        }
        int parent = -1;
        if (key != "root") {
          const auto it = bone_index.find(std::string(key));
          if (it == bone_index.end()) {
            throw InputError(path, line.number, ":hierarchy names unknown bone " + Quote(key));
          }
          parent = it->second;
        }
        if (line.tokens.size() < 2) throw InputError(path, line.number, ":hierarchy line lists no children");
        for (size_t i = 1; i < line.tokens.size(); ++i) {
          const auto it = bone_index.find(std::string(line.tokens[i]));
          if (it == bone_index.end()) {
            throw InputError(path, line.number, ":hierarchy names unknown bone " + Quote(line.tokens[i]));
          }
          if (parent_of[it->second] != -2) {
            throw InputError(path, line.number, "bone " + Quote(line.tokens[i]) + " has two parents");
          }
          parent_of[it->second] = parent;
          children[parent].push_back(it->second);
        }
        break;
      }
    }
  }
  if (open_bone) {
    throw InputError(path, last_line, "file ends inside bone " + Quote(open_bone->name) +
                                          " (begun on line " + std::to_string(open_bone->line) + ")");
  }
  if (!have_root) throw InputError(path, last_line, "no :root section (is this an ASF file?)");
  if (!seen_bonedata) throw InputError(path, last_line, "no :bonedata section");
  if (!seen_hierarchy) throw InputError(path, last_line, "no :hierarchy section (truncated file?)");
  if (hierarchy != HierarchyState::kClosed) throw InputError(path, last_line, ":hierarchy has no 'end' (truncated file?)");
  if (root_order.empty()) throw InputError(path, "the :root section has no 'order'");

  const double unit_m = kInchM / length_unit;
  const double to_deg = radians ? kRadToDeg : 1.0;
  std::vector<Joint> joints;
  std::vector<Mat3> axis_frame;  // C per joint
  Joint root;
  root.name = "root";
  root.offset_m = root_position * unit_m;
  root.channels = root_order;
  root.rotation_order = AcclaimRotationOrder(root_order);
  root.pre_rotation = AxisFrame(root_orientation * to_deg, root_axis);
  joints.push_back(root);
  axis_frame.push_back(root.pre_rotation);

  // Depth-first from the root with an explicit stack (no recursion depth
  // limit on hostile input); children keep their :hierarchy order.
  std::vector<std::pair<int, int>> stack;  // (bone, parent joint)
  const auto push_children = [&](int bone_or_root, int joint) {
    const auto it = children.find(bone_or_root);
    if (it == children.end()) return;
    for (auto c = it->second.rbegin(); c != it->second.rend(); ++c) stack.emplace_back(*c, joint);
  };
  push_children(-1, 0);
  while (!stack.empty()) {
    const auto [b, parent_joint] = stack.back();
    stack.pop_back();
    const AsfBone& bone = bones[b];
    Joint j;
    j.name = bone.name;
    j.parent = parent_joint;
    const Mat3 c = AxisFrame(*bone.axis * to_deg, bone.axis_order);
    j.pre_rotation = axis_frame[parent_joint].transpose() * c;
    j.offset_m = joints[parent_joint].tip_offset_m;
    j.tip_offset_m = c.transpose() * (*bone.direction * (*bone.length * unit_m));
    j.channels = bone.dof;
    j.rotation_order = AcclaimRotationOrder(bone.dof);
    const int index = static_cast<int>(joints.size());
    joints.push_back(std::move(j));
    axis_frame.push_back(c);
    push_children(b, index);
  }
  if (joints.size() != bones.size() + 1) {
    for (size_t b = 0; b < bones.size(); ++b) {
      if (parent_of[b] == -2) {
        throw InputError(path, bones[b].line, "bone " + Quote(bones[b].name) + " is not attached in :hierarchy");
      }
    }
    throw InputError(path, last_line, ":hierarchy has a cycle not connected to the root");
  }
  Skeleton skeleton(std::move(joints), name);
  skeleton.set_file_length_unit_m(unit_m);
  skeleton.set_file_angles_in_radians(radians);
  return skeleton;
}

Motion ReadAmc(const std::string& path, const Skeleton& skeleton, double fps) {
  return ParseAmc(mocap_internal::ReadTextFile(path), path, skeleton, fps);
}

Motion ParseAmc(const std::string& text, const std::string& path, const Skeleton& skeleton, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw OptionsError("fps must be > 0 (got " + std::to_string(fps) + ")");
  }
  if (skeleton.NumJoints() == 0) throw std::invalid_argument("ParseAmc: empty skeleton");
  const std::vector<TextLine> lines = SplitLines(text, path, '#');
  if (lines.empty()) throw InputError(path, "empty file: no AMC frames");

  std::unordered_map<std::string, int> joint_of;
  int num_dof_joints = 0;
  for (int j = 0; j < skeleton.NumJoints(); ++j) {
    joint_of[skeleton.joint(j).name] = j;
    if (!skeleton.joint(j).channels.empty()) ++num_dof_joints;
  }
  bool radians = skeleton.file_angles_in_radians();
  const double unit_m = skeleton.file_length_unit_m();
  const int num_channels = skeleton.NumChannels();

  std::vector<double> values;
  std::vector<int64_t> seen_in_frame(skeleton.NumJoints(), -1);
  int64_t frame_count = 0;
  int64_t expected_number = -1;
  int64_t frame_line = 0;
  int seen_joints = 0;
  const auto finish_frame = [&](int64_t line) {
    if (frame_count == 0 || seen_joints == num_dof_joints) return;
    for (int j = 0; j < skeleton.NumJoints(); ++j) {
      if (!skeleton.joint(j).channels.empty() && seen_in_frame[j] != frame_count) {
        throw InputError(path, line, "frame " + std::to_string(expected_number - 1) + " (line " +
                                         std::to_string(frame_line) + ") has no line for bone " +
                                         Quote(skeleton.joint(j).name) + " (truncated file?)");
      }
    }
  };

  for (const TextLine& line : lines) {
    const std::string_view key = line.tokens[0];
    if (key.front() == ':') {
      if (frame_count > 0) throw InputError(path, line.number, "header keyword " + Quote(key) + " after the first frame");
      const std::string k = Lower(key);
      if (k == ":degrees") {
        radians = false;
      } else if (k == ":radians") {
        radians = true;
      } else if (k != ":fully-specified") {
        throw InputError(path, line.number, "unknown AMC keyword " + Quote(key));
      }
      if (line.tokens.size() != 1) throw InputError(path, line.number, "unexpected text after " + Quote(key));
      continue;
    }
    const bool is_number = key.find_first_not_of("0123456789") == std::string_view::npos;
    if (is_number) {
      if (line.tokens.size() != 1) throw InputError(path, line.number, "a frame number line holds one number");
      const int64_t number = mocap_internal::ParseCount(key, path, line.number, "frame number");
      // The next frame's number is number + 1, which must not overflow.
      if (number == std::numeric_limits<int64_t>::max())
        throw InputError(path, line.number, "frame number " + std::to_string(number) + " is too large");
      finish_frame(line.number);
      if (frame_count > 0 && number != expected_number) {
        throw InputError(path, line.number, "frames out of order: expected frame " +
                                                std::to_string(expected_number) + ", got " +
                                                std::to_string(number));
      }
      if (frame_count + 1 > kMaxMotionFrames)
        throw InputError(path, line.number, "frame " + std::to_string(number) + ": too many frames; " +
                                                LimitText("a motion", kMaxMotionFrames, "frames"));
      if ((frame_count + 1) * num_channels > kMaxMotionValues)
        throw InputError(path, line.number, "frame " + std::to_string(number) + ": too many values (" +
                                                std::to_string(num_channels) + " channels per frame); " +
                                                LimitText("a motion", kMaxMotionValues, "values"));
      ++frame_count;
      expected_number = number + 1;
      frame_line = line.number;
      seen_joints = 0;
      values.resize(values.size() + num_channels, 0.0);
      continue;
    }
    if (frame_count == 0) {
      throw InputError(path, line.number, "not an AMC file: expected a frame number or ':' header, got " + Quote(key));
    }
    const auto it = joint_of.find(std::string(key));
    if (it == joint_of.end()) {
      throw InputError(path, line.number, "bone " + Quote(key) + " is not in skeleton " +
                                              Quote(skeleton.name()) + " (AMC and ASF do not match?)");
    }
    const int j = it->second;
    const Joint& joint = skeleton.joint(j);
    if (seen_in_frame[j] == frame_count) {
      throw InputError(path, line.number, "bone " + Quote(key) + " appears twice in frame " +
                                              std::to_string(expected_number - 1));
    }
    if (line.tokens.size() != joint.channels.size() + 1) {
      throw InputError(path, line.number, "bone " + Quote(key) + " needs " +
                                              std::to_string(joint.channels.size()) + " values, got " +
                                              std::to_string(line.tokens.size() - 1));
    }
    seen_in_frame[j] = frame_count;
    ++seen_joints;
    double* row = values.data() + (frame_count - 1) * num_channels + joint.first_channel;
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const double v = ParseNumber(line.tokens[c + 1], path, line.number, joint.name);
      if (IsRotation(joint.channels[c])) {
        row[c] = radians ? v * kRadToDeg : v;
      } else {
        row[c] = v * unit_m;
      }
    }
  }
  finish_frame(lines.back().number);
  if (frame_count == 0) throw InputError(path, lines.back().number, "no frames (truncated file?)");

  Motion motion;
  motion.skeleton = skeleton;
  motion.fps = fps;
  motion.source = path;
  motion.frames = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), frame_count, num_channels);
  return motion;
}

}  // namespace hgpt
