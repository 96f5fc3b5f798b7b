#include "core/tracking/model_set_io.h"

#include <cstdio>
#include <functional>
#include <optional>
#include <sstream>

#include "core/common/error.h"
#include "core/common/input_limits.h"
#include "core/common/version.h"

namespace hgpt {
namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) s += (i ? "," : "") + items[i];
  return s;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

// Records of motion 0 keep the names of a version-1 file; motion m > 0 has
// them under "motion/m/" (docs/formats.md: Model set file).
std::string MotionPrefix(int m) { return m == 0 ? "" : "motion/" + std::to_string(m) + "/"; }

// The archive header's model_set_version must be one this build reads
// (docs/formats.md: Model set file).
void CheckModelSetVersion(const ModelArchive& archive, const std::string& source) {
  for (const auto& [key, value] : archive.settings()) {
    if (key != "model_set_version") continue;
    for (int v = kOldestModelSetVersion; v <= kModelSetVersion; ++v)
      if (value == std::to_string(v)) return;
    throw InputError(source, "model set version '" + value.substr(0, 40) + "' in the archive header; this build reads versions " +
                                 std::to_string(kOldestModelSetVersion) + " to " + std::to_string(kModelSetVersion) +
                                 " (a model set from a newer hgptrack?)");
  }
  throw InputError(source, "the archive header has no model_set_version (not a model set written by hgptrack train)");
}

}  // namespace

ModelRecord SkeletonToRecord(const Skeleton& skeleton, const std::string& name) {
  ModelRecord r;
  r.name = name;
  r.type = "skeleton";
  r.SetSetting("name", skeleton.name());
  std::vector<std::string> names;
  const int j = skeleton.NumJoints();
  MatX offset(j, 3), tip(j, 3), pre(j, 9);
  std::vector<int> parent, channel_count, channels, order_count, order;
  for (int i = 0; i < j; ++i) {
    const Joint& jt = skeleton.joint(i);
    names.push_back(jt.name);
    parent.push_back(jt.parent);
    offset.row(i) = jt.offset_m.transpose();
    tip.row(i) = jt.tip_offset_m.transpose();
    for (int k = 0; k < 9; ++k) pre(i, k) = jt.pre_rotation(k / 3, k % 3);
    channel_count.push_back(static_cast<int>(jt.channels.size()));
    for (ChannelKind c : jt.channels) channels.push_back(static_cast<int>(c));
    order_count.push_back(static_cast<int>(jt.rotation_order.size()));
    for (ChannelKind c : jt.rotation_order) order.push_back(static_cast<int>(c));
  }
  r.SetSetting("joint_names", Join(names));
  r.AddInts("parent", parent);
  r.AddMatrix("offset_m", offset);
  r.AddMatrix("tip_offset_m", tip);
  r.AddMatrix("pre_rotation", pre);
  r.AddInts("channel_count", channel_count);
  r.AddInts("channels", channels);
  r.AddInts("rotation_order_count", order_count);
  r.AddInts("rotation_order", order);
  return r;
}

Skeleton SkeletonFromRecord(const ModelRecord& r, const std::string& source) {
  if (r.type != "skeleton") throw InputError(source, "record '" + r.name + "' is not a skeleton");
  const RecordReader in(r, source);
  const std::vector<std::string> names = Split(in.Setting("joint_names"));
  const int j = static_cast<int>(names.size());
  if (j == 0) throw InputError(source, "record '" + r.name + "' has no joints");
  const std::vector<int> parent = in.Ints("parent", j);
  const MatX offset = in.Matrix("offset_m", j, 3);
  const MatX tip = in.Matrix("tip_offset_m", j, 3);
  const MatX pre = in.Matrix("pre_rotation", j, 9);
  const std::vector<int> channel_count = in.Ints("channel_count", j);
  const std::vector<int> channels = in.Ints("channels");
  const std::vector<int> order_count = in.Ints("rotation_order_count", j);
  const std::vector<int> order = in.Ints("rotation_order");
  std::vector<Joint> joints(j);
  size_t c = 0, o = 0;
  auto kind = [&](int v) {
    if (v < 0 || v > static_cast<int>(ChannelKind::kRz))
      throw InputError(source, "record '" + r.name + "' has an unknown channel code " + std::to_string(v));
    return static_cast<ChannelKind>(v);
  };
  for (int i = 0; i < j; ++i) {
    Joint& jt = joints[i];
    jt.name = names[i];
    if (parent[i] < -1 || parent[i] >= i || (i == 0) != (parent[i] == -1))
      throw InputError(source, "record '" + r.name + "' joint " + std::to_string(i) + " has a bad parent");
    jt.parent = parent[i];
    jt.offset_m = offset.row(i).transpose();
    jt.tip_offset_m = tip.row(i).transpose();
    for (int k = 0; k < 9; ++k) jt.pre_rotation(k / 3, k % 3) = pre(i, k);
    if (channel_count[i] < 0 || c + channel_count[i] > channels.size() || order_count[i] < 0 ||
        o + order_count[i] > order.size())
      throw InputError(source, "record '" + r.name + "' channel tables are inconsistent");
    for (int k = 0; k < channel_count[i]; ++k) jt.channels.push_back(kind(channels[c++]));
    for (int k = 0; k < order_count[i]; ++k) jt.rotation_order.push_back(kind(order[o++]));
  }
  if (c != channels.size() || o != order.size())
    throw InputError(source, "record '" + r.name + "' channel tables are inconsistent");
  return Skeleton(std::move(joints), in.Setting("name"));
}

namespace {

// The records of one motion (its "set" record, full model and view models)
// under `prefix`.
void AddMotionRecords(const HierarchicalModelSet& set, const std::string& prefix, ModelArchive* archive) {
  const auto view_prefix = [&](size_t k) { return prefix + "view/" + std::to_string(k) + "/"; };
  ModelRecord s;
  s.name = prefix + "set";
  s.type = "model_set";
  s.SetSetting("motion", set.motion_label);
  s.SetSetting("fps", FormatSettingDouble(set.fps));
  s.SetSetting("trials", Join(set.trial_names));
  s.SetSetting("columns", Join(set.layout.names));
  s.SetSetting("grid_theta_step_deg", FormatSettingDouble(set.grid_options.theta_step_deg));
  s.SetSetting("grid_theta_offset_deg", FormatSettingDouble(set.grid_options.theta_offset_deg));
  s.SetSetting("grid_phi_step_deg", FormatSettingDouble(set.grid_options.phi_step_deg));
  s.SetSetting("grid_phi_min_deg", FormatSettingDouble(set.grid_options.phi_min_deg));
  s.SetSetting("grid_phi_max_deg", FormatSettingDouble(set.grid_options.phi_max_deg));
  s.SetSetting("num_views", std::to_string(set.views.size()));
  s.SetSetting("full_mean_step", FormatSettingDouble(set.full_mean_step));
  s.AddInts("sequence_lengths", set.sequence_lengths);
  s.AddInts("channel_of_column", set.layout.channel_of_column);
  s.AddMatrix("y_all", set.y_all);
  s.AddMatrix("extremities", set.extremities);
  MatX root(set.root.size(), 9);
  for (size_t i = 0; i < set.root.size(); ++i) {
    const RootMotion& m = set.root[i];
    root.row(i) << m.heading_deg, m.d_heading_deg, m.d_ground_m.x(), m.d_ground_m.y(), m.height_m,
        m.position_m.x(), m.position_m.y(), m.position_m.z(), 0.0;
  }
  s.AddMatrix("root", root);
  MatX steps(set.views.size(), 1);
  for (size_t k = 0; k < set.views.size(); ++k) steps(k, 0) = set.views[k].mean_step;
  s.AddMatrix("view_mean_step", steps);
  archive->Add(std::move(s));
  archive->Add(GpdmToRecord(set.full, prefix + "full/gpdm"));
  for (size_t k = 0; k < set.views.size(); ++k) {
    if (set.views[k].gpdm.empty()) continue;  // not trained yet (a checkpoint)
    archive->Add(GpdmToRecord(set.views[k].gpdm, view_prefix(k) + "gpdm"));
    archive->Add(GpRegressionToRecord(set.views[k].lift, view_prefix(k) + "lift"));
  }
}

// One motion from its records under `prefix` (the skeleton is shared).
// `skeleton` reads the shared skeleton record when first needed, so that a
// damaged "set" record is reported before a missing skeleton.
HierarchicalModelSet ReadMotion(const ModelArchive& archive, const std::string& prefix,
                                const std::function<const Skeleton&()>& skeleton, const std::string& source) {
  const auto view_prefix = [&](int k) { return prefix + "view/" + std::to_string(k) + "/"; };
  const ModelRecord* s = archive.Find(prefix + "set");
  if (s == nullptr || s->type != "model_set")
    throw InputError(source, "model set lacks the '" + prefix + "set' record");
  const RecordReader in(*s, source);
  HierarchicalModelSet set;
  // Version 1 files have no label.
  for (const auto& [key, value] : s->settings)
    if (key == "motion") set.motion_label = value;
  if (set.motion_label.empty()) throw InputError(source, "record '" + s->name + "' has an empty motion label");
  set.fps = in.SettingDouble("fps");
  set.trial_names = Split(in.Setting("trials"));
  set.layout.names = Split(in.Setting("columns"));
  set.grid_options.theta_step_deg = in.SettingDouble("grid_theta_step_deg");
  set.grid_options.theta_offset_deg = in.SettingDouble("grid_theta_offset_deg");
  set.grid_options.phi_step_deg = in.SettingDouble("grid_phi_step_deg");
  set.grid_options.phi_min_deg = in.SettingDouble("grid_phi_min_deg");
  set.grid_options.phi_max_deg = in.SettingDouble("grid_phi_max_deg");
  std::string grid_error;
  if (!set.grid_options.Check(&grid_error)) throw InputError(source, "bad view grid: " + grid_error);
  const int num_views = static_cast<int>(in.SettingInt("num_views", 0, kMaxViewGridViews));
  set.full_mean_step = in.SettingDouble("full_mean_step");
  set.sequence_lengths = in.Ints("sequence_lengths");
  int64_t total_frames = 0;  // int64: the sum of damaged lengths must not overflow
  for (int len : set.sequence_lengths) {
    if (len < 2) throw InputError(source, "record 'set' has a training sequence shorter than 2 frames");
    total_frames += len;
  }
  // Each frame is a row of y_all below; a count no block could hold is
  // refused here, before it is used as a size.
  if (total_frames > static_cast<int64_t>(kMaxModelBlockDimension))
    throw InputError(source, "record 'set' has " + std::to_string(total_frames) + " training frames; " +
                                 LimitText("a block's rows", kMaxModelBlockDimension, "rows"));
  const int total = static_cast<int>(total_frames);
  const int d = static_cast<int>(set.layout.names.size());
  set.layout.channel_of_column = in.Ints("channel_of_column", d);
  set.y_all = in.Matrix("y_all", total, d);
  set.extremities = in.Matrix("extremities", total, 15);
  const MatX root = in.Matrix("root", total, 9);
  for (int i = 0; i < total; ++i) {
    RootMotion m;
    m.heading_deg = root(i, 0);
    m.d_heading_deg = root(i, 1);
    m.d_ground_m = Vec2(root(i, 2), root(i, 3));
    m.height_m = root(i, 4);
    m.position_m = Vec3(root(i, 5), root(i, 6), root(i, 7));
    set.root.push_back(m);
  }
  set.skeleton = skeleton();
  for (int c : set.layout.channel_of_column) {
    if (c < 0 || c >= set.skeleton.NumChannels())
      throw InputError(source, "record '" + s->name + "' maps a column to channel " + std::to_string(c) + " of a skeleton with " +
                                   std::to_string(set.skeleton.NumChannels()));
  }
  const ModelRecord* full = archive.Find(prefix + "full/gpdm");
  if (full == nullptr) throw InputError(source, "model set lacks the '" + prefix + "full/gpdm' record");
  set.full = GpdmFromRecord(*full, source);
  if (set.full.NumFrames() != total || set.full.DataDim() != d)
    throw InputError(source, "record '" + prefix + "full/gpdm' does not match the training data (" +
                                 std::to_string(set.full.NumFrames()) + " x " + std::to_string(set.full.DataDim()) +
                                 " vs " + std::to_string(total) + " x " + std::to_string(d) + ")");
  const MatX steps = in.Matrix("view_mean_step", num_views, 1);
  if (num_views != 0 && num_views != ViewGrid(set.grid_options).Size())
    throw InputError(source, "model set has " + std::to_string(num_views) + " views for a grid of " +
                                 std::to_string(ViewGrid(set.grid_options).Size()));
  set.views.resize(num_views);
  for (int k = 0; k < num_views; ++k) {
    const ModelRecord* g = archive.Find(view_prefix(k) + "gpdm");
    const ModelRecord* l = archive.Find(view_prefix(k) + "lift");
    if (g == nullptr && l == nullptr) continue;  // a checkpoint: view k not trained yet
    if (g == nullptr || l == nullptr) throw InputError(source, "model set lacks a record of view " + std::to_string(k));
    set.views[k].gpdm = GpdmFromRecord(*g, source);
    set.views[k].lift = GpRegressionFromRecord(*l, source);
    set.views[k].mean_step = steps(k, 0);
    if (set.views[k].gpdm.NumFrames() != total || set.views[k].gpdm.DataDim() != 2 * kNumExtremities ||
        set.views[k].lift.NumTrain() != total || set.views[k].lift.InputDim() != 3 || set.views[k].lift.OutputDim() != 3)
      throw InputError(source, "the models of view " + std::to_string(k) + " do not match the training data");
  }
  return set;
}

}  // namespace

ModelArchive ModelSetToArchive(const HierarchicalModelSet& set) {
  ModelArchive archive;
  archive.settings().push_back({"content", "hgptrack model set"});
  archive.settings().push_back({"model_set_version", std::to_string(kModelSetVersion)});
  // The build that writes the file (docs/formats.md: Model set file).
  archive.settings().push_back({"hgptrack_version", BuildVersion()});
  archive.settings().push_back({"num_motions", std::to_string(set.NumMotions())});
  archive.Add(SkeletonToRecord(set.skeleton, "skeleton"));
  for (int m = 0; m < set.NumMotions(); ++m) AddMotionRecords(set.MotionModels(m), MotionPrefix(m), &archive);
  return archive;
}

HierarchicalModelSet ModelSetFromArchive(const ModelArchive& archive, const std::string& source) {
  const ModelRecord* s = archive.Find("set");
  if (s == nullptr || s->type != "model_set")
    throw InputError(source, "not a model set file (no 'set' record; is it a single GPDM or regression file?)");
  CheckModelSetVersion(archive, source);
  std::string version, hgptrack_version;
  int num_motions = 1;  // version 1: one motion
  bool has_num_motions = false;
  for (const auto& [key, value] : archive.settings()) {
    if (key == "hgptrack_version") hgptrack_version = value;
    if (key == "model_set_version") version = value;
    if (key == "num_motions") {
      has_num_motions = true;
      size_t used = 0;
      try {
        num_motions = std::stoi(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != value.size() || num_motions < 1 || num_motions > kMaxMotions)
        throw InputError(source, "the archive header's num_motions '" + value.substr(0, 40) + "' is not in [1, " +
                                     std::to_string(kMaxMotions) + "]");
    }
  }
  if (version != "1" && !has_num_motions)
    throw InputError(source, "the archive header has no num_motions (a version-" + version.substr(0, 40) +
                                 " model set needs it)");
  std::optional<Skeleton> shared;
  const auto skeleton = [&]() -> const Skeleton& {
    if (!shared) {
      const ModelRecord* sk = archive.Find("skeleton");
      if (sk == nullptr) throw InputError(source, "model set lacks the 'skeleton' record");
      shared = SkeletonFromRecord(*sk, source);
    }
    return *shared;
  };
  HierarchicalModelSet set = ReadMotion(archive, MotionPrefix(0), skeleton, source);
  for (int m = 1; m < num_motions; ++m) set.AddMotion(ReadMotion(archive, MotionPrefix(m), skeleton, source), source);
  set.hgptrack_version = hgptrack_version;
  for (HierarchicalModelSet& other : set.other_motions) other.hgptrack_version = hgptrack_version;
  return set;
}

void SaveModelSet(const HierarchicalModelSet& set, const std::string& path) {
  // ModelArchive::Save writes beside the target and renames, so an
  // interrupted save never leaves a damaged file where a good one was.
  ModelSetToArchive(set).Save(path);
}

void AddPartialAnglesRecord(const PartialAnglesModel& model, ModelArchive* archive) {
  if (model.empty()) throw std::invalid_argument("AddPartialAnglesRecord: empty model");
  if (static_cast<int>(model.y_all_columns.size()) != model.gpdm.DataDim())
    throw std::invalid_argument("AddPartialAnglesRecord: columns do not match the model's data dimension");
  ModelRecord r = GpdmToRecord(model.gpdm, kPartialAnglesRecordName);
  std::vector<std::string> columns;
  for (int c : model.y_all_columns) columns.push_back(std::to_string(c));
  r.SetSetting("y_all_columns", Join(columns));
  archive->Add(std::move(r));
}

bool FindPartialAnglesModel(const ModelArchive& archive, const std::string& source, PartialAnglesModel* model) {
  const ModelRecord* r = archive.Find(kPartialAnglesRecordName);
  if (r == nullptr) return false;
  PartialAnglesModel m;
  m.gpdm = GpdmFromRecord(*r, source);
  for (const std::string& c : Split(RecordReader(*r, source).Setting("y_all_columns"))) {
    size_t used = 0;
    int value = -1;
    try {
      value = std::stoi(c, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != c.size() || value < 0)
      throw InputError(source, "record '" + r->name + "' has a bad column index '" + c + "'");
    m.y_all_columns.push_back(value);
  }
  if (static_cast<int>(m.y_all_columns.size()) != m.gpdm.DataDim())
    throw InputError(source, "record '" + r->name + "' names " + std::to_string(m.y_all_columns.size()) +
                                 " columns for a model of " + std::to_string(m.gpdm.DataDim()));
  *model = std::move(m);
  return true;
}


HierarchicalModelSet LoadModelSet(const std::string& path) {
  return ModelSetFromArchive(ModelArchive::Load(path), path);
}

}  // namespace hgpt
