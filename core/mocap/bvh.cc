#include "core/mocap/bvh.h"

#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_set>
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

std::optional<ChannelKind> ChannelFromBvh(std::string_view token) {
  const std::string t = Lower(token);
  if (t == "xposition") return ChannelKind::kTx;
  if (t == "yposition") return ChannelKind::kTy;
  if (t == "zposition") return ChannelKind::kTz;
  if (t == "xrotation") return ChannelKind::kRx;
  if (t == "yrotation") return ChannelKind::kRy;
  if (t == "zrotation") return ChannelKind::kRz;
  return std::nullopt;
}

int TranslationAxis(ChannelKind kind) {
  return kind == ChannelKind::kTx ? 0 : kind == ChannelKind::kTy ? 1 : 2;
}

// A cursor over the tokens of the hierarchy part.
class TokenStream {
 public:
  TokenStream(const std::vector<TextLine>& lines, const std::string& path) : lines_(lines), path_(path) {}
  bool AtEnd() const { return line_ >= lines_.size(); }
  int64_t Line() const {
    if (lines_.empty()) return 1;
    return AtEnd() ? lines_.back().number : lines_[line_].number;
  }
  // Index of the current line, for the motion part that is read line-wise.
  size_t LineIndex() const { return line_; }
  bool AtLineStart() const { return token_ == 0; }
  std::string_view Next(std::string_view what) {
    if (AtEnd()) throw InputError(path_, Line(), "file ends where " + std::string(what) + " was expected (truncated file?)");
    const std::string_view t = lines_[line_].tokens[token_];
    last_line_ = lines_[line_].number;
    if (++token_ == lines_[line_].tokens.size()) {
      token_ = 0;
      ++line_;
    }
    return t;
  }
  // The rest of the current line (a joint name may contain spaces).
  std::string RestOfLine(int64_t line) {
    std::string s;
    while (!AtEnd() && lines_[line_].number == line && lines_[line_].tokens[token_] != "{") {
      if (!s.empty()) s += ' ';
      s += std::string(Next("a name"));
    }
    return s;
  }
  void Expect(std::string_view keyword) {
    const std::string_view t = Next(std::string("'").append(keyword).append("'"));
    if (Lower(t) != Lower(keyword)) {
      throw InputError(path_, last_line_, "expected '" + std::string(keyword) + "', got " + Quote(t));
    }
  }
  double Number(std::string_view what) {
    const std::string_view t = Next(what);
    return ParseNumber(t, path_, last_line_, what);
  }
  int64_t last_line() const { return last_line_; }

 private:
  const std::vector<TextLine>& lines_;
  const std::string& path_;
  size_t line_ = 0;
  size_t token_ = 0;
  int64_t last_line_ = 0;
};

void AppendNumber(std::string* out, double v, int precision) {
  if (v == 0.0) v = 0.0;  // no "-0"
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::general, precision);
  out->append(buffer, result.ptr);
}

std::string BvhName(const std::string& name, int index) {
  if (name.empty()) return "joint" + std::to_string(index);
  std::string s = name;
  for (char& c : s) {
    if (c == ' ' || c == '\t' || c == '{' || c == '}') c = '_';
  }
  return s;
}

}  // namespace

bool BvhReadOptions::Check(std::string* error) const {
  if (!(length_unit_m > 0.0) || !std::isfinite(length_unit_m)) {
    if (error) *error = "length_unit_m must be > 0 (got " + std::to_string(length_unit_m) + ")";
    return false;
  }
  return true;
}

bool BvhWriteOptions::Check(std::string* error) const {
  if (!(length_unit_m > 0.0) || !std::isfinite(length_unit_m)) {
    if (error) *error = "length_unit_m must be > 0 (got " + std::to_string(length_unit_m) + ")";
    return false;
  }
  if (precision < 1 || precision > 17) {
    if (error) *error = "precision must be in [1, 17] (got " + std::to_string(precision) + ")";
    return false;
  }
  return true;
}

Motion ReadBvh(const std::string& path, const BvhReadOptions& options) {
  return ParseBvh(mocap_internal::ReadTextFile(path), path, options);
}

Motion ParseBvh(const std::string& text, const std::string& path, const BvhReadOptions& options) {
  ThrowIfInvalid(options);
  const std::vector<TextLine> lines = SplitLines(text, path, '\0');
  if (lines.empty()) throw InputError(path, "empty file: no BVH HIERARCHY");
  TokenStream in(lines, path);
  {
    const std::string_view first = in.Next("HIERARCHY");
    if (Lower(first) != "hierarchy") {
      throw InputError(path, in.last_line(), "not a BVH file: expected 'HIERARCHY', got " + Quote(first));
    }
  }
  in.Expect("ROOT");
  std::vector<Joint> joints;
  std::vector<std::optional<Vec3>> end_site;
  std::vector<bool> has_offset;
  std::unordered_set<std::string> names;
  std::vector<int> stack;
  const auto open_joint = [&](int parent) {
    const int64_t line = in.last_line();
    Joint j;
    j.name = in.RestOfLine(line);
    j.parent = parent;
    if (j.name.empty()) throw InputError(path, line, "joint has no name");
    if (!names.insert(j.name).second) throw InputError(path, line, "joint name " + Quote(j.name) + " is used twice");
    in.Expect("{");
    joints.push_back(std::move(j));
    end_site.emplace_back();
    has_offset.push_back(false);
    stack.push_back(static_cast<int>(joints.size()) - 1);
  };
  open_joint(-1);
  while (!stack.empty()) {
    const std::string_view t = in.Next("'}' of joint " + joints[stack.back()].name);
    const std::string k = Lower(t);
    Joint& joint = joints[stack.back()];
    if (k == "offset") {
      if (has_offset[stack.back()]) throw InputError(path, in.last_line(), "joint " + Quote(joint.name) + " has two OFFSETs");
      for (int i = 0; i < 3; ++i) joint.offset_m(i) = in.Number("OFFSET") * options.length_unit_m;
      has_offset[stack.back()] = true;
    } else if (k == "channels") {
      if (!joint.channels.empty()) throw InputError(path, in.last_line(), "joint " + Quote(joint.name) + " has two CHANNELS lines");
      const int64_t line = in.last_line();
      const int64_t n = mocap_internal::ParseCount(in.Next("channel count"), path, line, "CHANNELS count");
      if (n > 6) throw InputError(path, line, "CHANNELS count must be at most 6, got " + std::to_string(n));
      for (int64_t i = 0; i < n; ++i) {
        const std::string_view name = in.Next("a channel name");
        const auto kind = ChannelFromBvh(name);
        if (!kind) throw InputError(path, in.last_line(), "unknown channel " + Quote(name));
        for (ChannelKind seen : joint.channels) {
          if (seen == *kind) throw InputError(path, in.last_line(), "channel " + Quote(name) + " listed twice");
        }
        joint.channels.push_back(*kind);
        if (IsRotation(*kind)) joint.rotation_order.push_back(*kind);
      }
    } else if (k == "joint") {
      if (!has_offset[stack.back()]) throw InputError(path, in.last_line(), "joint " + Quote(joint.name) + " has no OFFSET before its children");
      open_joint(stack.back());
    } else if (k == "end") {
      const int owner = stack.back();
      in.Expect("Site");
      in.Expect("{");
      in.Expect("OFFSET");
      Vec3 tip;
      for (int i = 0; i < 3; ++i) tip(i) = in.Number("End Site OFFSET") * options.length_unit_m;
      in.Expect("}");
      if (end_site[owner]) throw InputError(path, in.last_line(), "joint " + Quote(joints[owner].name) + " has two End Sites");
      end_site[owner] = tip;
    } else if (k == "}") {
      if (!has_offset[stack.back()]) throw InputError(path, in.last_line(), "joint " + Quote(joint.name) + " has no OFFSET");
      stack.pop_back();
    } else {
      throw InputError(path, in.last_line(), "unexpected " + Quote(t) + " in joint " + Quote(joint.name));
    }
  }
  {
    const std::string_view t = in.Next("'MOTION'");
    if (Lower(t) != "motion") {
      throw InputError(path, in.last_line(), Lower(t) == "root" ? "only one ROOT is supported"
                                                                 : "expected 'MOTION', got " + Quote(t));
    }
  }
  // "Frames: N" and "Frame Time: t" (also tolerated: "Frames :" spacing).
  std::string_view t = in.Next("'Frames:'");
  if (Lower(t) == "frames") {
    in.Expect(":");
  } else if (Lower(t) != "frames:") {
    throw InputError(path, in.last_line(), "expected 'Frames:', got " + Quote(t));
  }
  const int64_t frames_line = in.last_line();
  const int64_t num_frames = mocap_internal::ParseCount(in.Next("the frame count"), path, frames_line, "Frames");
  if (num_frames < 1) throw InputError(path, frames_line, "Frames must be >= 1");
  if (num_frames > kMaxMotionFrames)
    throw InputError(path, frames_line, "Frames is " + std::to_string(num_frames) + "; " +
                                            LimitText("a motion", kMaxMotionFrames, "frames"));
  in.Expect("Frame");
  t = in.Next("'Time:'");
  if (Lower(t) == "time") {
    in.Expect(":");
  } else if (Lower(t) != "time:") {
    throw InputError(path, in.last_line(), "expected 'Time:', got " + Quote(t));
  }
  const double frame_time = in.Number("Frame Time");
  if (!(frame_time > 0.0)) throw InputError(path, in.last_line(), "Frame Time must be > 0");
  if (!in.AtLineStart()) throw InputError(path, in.last_line(), "text after Frame Time on its line");

  // Tips: the End Site, else the first child's start, else the joint itself.
  for (size_t j = 0; j < joints.size(); ++j) {
    if (end_site[j]) joints[j].tip_offset_m = *end_site[j];
  }
  for (size_t j = joints.size(); j-- > 1;) {
    const int p = joints[j].parent;
    if (!end_site[p]) joints[p].tip_offset_m = joints[j].offset_m;  // ends as the first child
  }
  Skeleton skeleton(std::move(joints));
  skeleton.set_file_length_unit_m(options.length_unit_m);
  const int num_channels = skeleton.NumChannels();
  if (num_frames * num_channels > kMaxMotionValues)
    throw InputError(path, frames_line, std::to_string(num_frames) + " frames of " + std::to_string(num_channels) +
                                            " channels; " + LimitText("a motion", kMaxMotionValues, "values"));

  // Motion: one frame per line.
  const size_t first = in.LineIndex();
  const size_t available = lines.size() - first;
  if (available < static_cast<size_t>(num_frames)) {
    throw InputError(path, lines.back().number, "Frames says " + std::to_string(num_frames) + " but the file has " +
                                                    std::to_string(available) + " frame lines (truncated file?)");
  }
  if (available > static_cast<size_t>(num_frames)) {
    throw InputError(path, lines[first + num_frames].number,
                     "text after the last of the " + std::to_string(num_frames) + " frames");
  }
  MatX frames(num_frames, num_channels);
  for (int64_t f = 0; f < num_frames; ++f) {
    const TextLine& line = lines[first + f];
    if (static_cast<int>(line.tokens.size()) != num_channels) {
      throw InputError(path, line.number, "frame " + std::to_string(f + 1) + " has " + std::to_string(line.tokens.size()) +
                                              " values, the hierarchy has " + std::to_string(num_channels) + " channels");
    }
    for (int c = 0; c < num_channels; ++c) {
      frames(f, c) = ParseNumber(line.tokens[c], path, line.number, "frame value");
    }
  }
  // Position channels give the joint's translation from its parent, replacing
  // OFFSET (what Blender and MotionBuilder do); our model adds them to it.
  for (int c = 0; c < num_channels; ++c) {
    const ChannelRef& ref = skeleton.channels()[c];
    if (IsRotation(ref.kind)) continue;
    const double offset = skeleton.joint(ref.joint).offset_m(TranslationAxis(ref.kind));
    frames.col(c) = (frames.col(c) * options.length_unit_m).array() - offset;
  }

  Motion motion;
  motion.skeleton = std::move(skeleton);
  motion.frames = std::move(frames);
  double fps = 1.0 / frame_time;
  // ".0083333" means 120 fps: snap rates written with few digits.
  if (std::abs(fps - std::round(fps)) < 1e-3 * fps) fps = std::round(fps);
  motion.fps = fps;
  motion.source = path;
  return motion;
}

BvhFormatter::BvhFormatter(const Skeleton& skeleton, double fps, const BvhWriteOptions& options)
    : skeleton_(skeleton), fps_(fps), options_(options) {
  ThrowIfInvalid(options_);
  const int n = skeleton_.NumJoints();
  if (n == 0) throw std::invalid_argument("FormatBvh: empty skeleton");
  if (!(fps_ > 0.0) || !std::isfinite(fps_)) throw std::invalid_argument("FormatBvh: fps must be > 0");
  // Rest frames: G_j = G_P * pre_j. The BVH joint j is world-aligned at rest:
  // its frame is world_from_j * G_j^-1, so its local rotation is
  // L_j = G_P * pre_j * Channels_j * pre_j^-1 * G_P^-1 and offsets and tips
  // are re-expressed in world-aligned axes (G_P * offset_j, G_j * tip_j).
  rest_.resize(n);
  writes_position_.assign(n, false);
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton_.joint(j);
    rest_[j] = (joint.parent < 0 ? Mat3::Identity() : rest_[joint.parent]) * joint.pre_rotation;
    for (ChannelKind kind : joint.channels) {
      if (!IsRotation(kind)) writes_position_[j] = true;
    }
  }
  writes_position_[0] = true;
  // BVH names are single tokens; sanitising may make two equal, so keep
  // them unique (the reader rejects duplicates).
  names_.resize(n);
  std::unordered_set<std::string> used;
  for (int j = 0; j < n; ++j) {
    std::string name = BvhName(skeleton_.joint(j).name, j);
    if (used.count(name)) name += "_" + std::to_string(j);
    while (used.count(name)) name += "_";
    used.insert(name);
    names_[j] = name;
  }
  children_.resize(n);
  for (int j = 1; j < n; ++j) children_[skeleton_.joint(j).parent].push_back(j);
  // Frame values follow the written (depth-first) joint order, which differs
  // from joint order for skeletons stored breadth-first.
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    written_order_.push_back(j);
    for (auto c = children_[j].rbegin(); c != children_[j].rend(); ++c) stack.push_back(*c);
  }
  previous_.assign(n, Vec3::Zero());
}

Mat3 BvhFormatter::ParentRest(int j) const {
  const int p = skeleton_.joint(j).parent;
  return p < 0 ? Mat3::Identity() : rest_[p];
}

std::string BvhFormatter::Header(const std::string& frame_count_text) const {
  const double to_unit = 1.0 / options_.length_unit_m;
  const int precision = options_.precision;
  std::string out;
  out.reserve(4096);
  out += "HIERARCHY\n";
  // Iterative depth-first writing; -1 - j on the stack closes joint j.
  std::vector<int> stack = {0};
  int depth = 0;
  const auto indent = [&](int d) { out.append(static_cast<size_t>(d), '\t'); };
  const auto vec = [&](const Vec3& v) {
    for (int i = 0; i < 3; ++i) {
      out += ' ';
      AppendNumber(&out, v(i) * to_unit, precision);
    }
  };
  while (!stack.empty()) {
    const int item = stack.back();
    stack.pop_back();
    if (item < 0) {
      const int j = -1 - item;
      const Joint& joint = skeleton_.joint(j);
      // End Site for leaves; for a non-leaf only when its tip is not where its
      // first child starts (our reader's rule), so no tip is lost.
      const bool tip_is_first_child =
          !children_[j].empty() &&
          (skeleton_.joint(children_[j].front()).offset_m - joint.tip_offset_m).norm() < 1e-12;
      if (!tip_is_first_child) {
        indent(depth);
        out += "End Site\n";
        indent(depth);
        out += "{\n";
        indent(depth + 1);
        out += "OFFSET";
        vec(rest_[j] * joint.tip_offset_m);
        out += '\n';
        indent(depth);
        out += "}\n";
      }
      --depth;
      indent(depth);
      out += "}\n";
      continue;
    }
    const int j = item;
    const Joint& joint = skeleton_.joint(j);
    indent(depth);
    out += (j == 0 ? "ROOT " : "JOINT ") + names_[j] + "\n";
    indent(depth);
    out += "{\n";
    ++depth;
    indent(depth);
    out += "OFFSET";
    vec(j == 0 ? Vec3::Zero() : Vec3(ParentRest(j) * joint.offset_m));
    out += '\n';
    indent(depth);
    out += writes_position_[j] ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                               : "CHANNELS 3 Zrotation Yrotation Xrotation\n";
    stack.push_back(-1 - j);
    for (auto c = children_[j].rbegin(); c != children_[j].rend(); ++c) stack.push_back(*c);
  }
  out += "MOTION\nFrames: " + frame_count_text + "\nFrame Time: ";
  AppendNumber(&out, 1.0 / fps_, 9);
  out += '\n';
  return out;
}

std::string BvhFormatter::FrameLine(const VecX& frame) {
  if (frame.size() != skeleton_.NumChannels()) throw std::invalid_argument("FormatBvh: frames do not match the skeleton");
  const double to_unit = 1.0 / options_.length_unit_m;
  const int precision = options_.precision;
  const std::array<ChannelKind, 3> zyx = {ChannelKind::kRz, ChannelKind::kRy, ChannelKind::kRx};
  std::string out;
  out.reserve(static_cast<size_t>(skeleton_.NumJoints()) * 3 * 12);
  bool first_value = true;
  for (int j : written_order_) {
    const Joint& joint = skeleton_.joint(j);
    const Mat3 g = ParentRest(j);
    if (writes_position_[j]) {
      Vec3 local = joint.offset_m;
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        if (!IsRotation(joint.channels[c])) local(TranslationAxis(joint.channels[c])) += frame(joint.first_channel + c);
      }
      const Vec3 p = g * local * to_unit;
      for (int i = 0; i < 3; ++i) {
        if (!first_value) out += ' ';
        first_value = false;
        AppendNumber(&out, p(i), precision);
      }
    }
    const Mat3 local_rotation =
        g * joint.pre_rotation * skeleton_.ChannelRotation(j, frame) * joint.pre_rotation.transpose() * g.transpose();
    const Vec3 angles = EulerFromRotation(local_rotation, zyx, frames_ == 0 ? nullptr : &previous_[j]);
    previous_[j] = angles;
    for (int i = 0; i < 3; ++i) {
      if (!first_value) out += ' ';
      first_value = false;
      AppendNumber(&out, angles(i), precision);
    }
  }
  out += '\n';
  ++frames_;
  return out;
}

std::string FormatBvh(const Motion& motion, const BvhWriteOptions& options) {
  if (motion.frames.cols() != motion.skeleton.NumChannels()) {
    throw std::invalid_argument("FormatBvh: frames do not match the skeleton");
  }
  BvhFormatter formatter(motion.skeleton, motion.fps, options);
  std::string out = formatter.Header(std::to_string(motion.NumFrames()));
  out.reserve(out.size() + static_cast<size_t>(motion.NumFrames()) * motion.skeleton.NumJoints() * 3 * 10);
  for (int f = 0; f < motion.NumFrames(); ++f) out += formatter.FrameLine(motion.frames.row(f).transpose());
  return out;
}

void WriteBvh(const Motion& motion, const std::string& path, const BvhWriteOptions& options) {
  const std::string text = FormatBvh(motion, options);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace hgpt
