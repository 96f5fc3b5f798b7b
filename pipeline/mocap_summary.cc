#include "pipeline/mocap_summary.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "core/mocap/extremities.h"
#include "pipeline/output_files.h"

namespace hgpt::pipeline {
namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

std::vector<MocapItem> LoadMocapItems(const std::vector<std::string>& files, double amc_fps) {
  std::vector<MocapItem> items;
  std::optional<Skeleton> skeleton;
  std::string asf_path;
  bool asf_used = true;
  const auto flush_asf = [&] {
    if (skeleton && !asf_used) {
      MocapItem item;
      item.files = asf_path;
      item.motion.skeleton = *skeleton;
      item.motion.source = asf_path;
      items.push_back(std::move(item));
    }
    asf_used = true;
  };
  for (const std::string& file : files) {
    const std::string ext = Extension(file);
    if (ext == ".asf") {
      flush_asf();
      skeleton = ReadAsf(file);
      asf_path = file;
      asf_used = false;
    } else if (ext == ".amc") {
      if (!skeleton) throw InputError(file, "an AMC file needs its ASF skeleton before it on the command line");
      MocapItem item;
      item.files = asf_path + " + " + file;
      item.motion = ReadAmc(file, *skeleton, amc_fps);
      item.has_motion = true;
      items.push_back(std::move(item));
      asf_used = true;
    } else if (ext == ".bvh") {
      MocapItem item;
      item.files = file;
      item.motion = ReadBvh(file);
      item.has_motion = true;
      items.push_back(std::move(item));
    } else {
      throw InputError(file, "unknown file type '" + ext + "' (expected .asf, .amc or .bvh)");
    }
  }
  flush_asf();
  return items;
}

nlohmann::json MocapItemJson(const MocapItem& item) {
  const Skeleton& s = item.motion.skeleton;
  nlohmann::json j;
  j["files"] = item.files;
  j["skeleton"] = s.name();
  j["joints"] = s.NumJoints();
  j["dof"] = s.NumChannels();
  int rotational = 0;
  for (const ChannelRef& c : s.channels()) rotational += IsRotation(c.kind);
  j["rotational_dof"] = rotational;
  j["joint_names"] = nlohmann::json::array();
  for (const Joint& joint : s.joints()) j["joint_names"].push_back(joint.name);
  if (item.has_motion) {
    j["frames"] = item.motion.NumFrames();
    j["fps"] = item.motion.fps;
    j["duration_s"] = item.motion.DurationS();
  }
  try {
    const ExtremityJoints ext = FindExtremityJoints(s);
    nlohmann::json points;
    for (int p = 0; p < kNumTrackedPoints; ++p) {
      points[kExtremityNames[p]] = {{"joint", s.joint(ext.joint[p]).name}, {"use_tip", ext.use_tip[p]}};
    }
    j["extremities"] = points;
  } catch (const InputError& e) {
    j["extremities_missing"] = e.what();  // reported, not fatal: info describes what is there
  }
  return j;
}

void WriteFeaturesCsv(const Motion& motion, const FeatureSet& features, const std::string& path) {
  std::ostringstream out;
  out << "frame,time_s";
  for (const std::string& name : features.names) out << ',' << name;
  out << ",heading_deg,d_heading_deg,d_ground_left_m,d_ground_forward_m,height_m,root_x_m,root_y_m,root_z_m\n";
  char buffer[64];
  const auto number = [&](double v) {
    std::snprintf(buffer, sizeof(buffer), "%.10g", v);
    out << ',' << buffer;
  };
  for (int r = 0; r < features.y_all.rows(); ++r) {
    out << features.source_frame[r];
    number(features.source_frame[r] / motion.fps);
    for (int c = 0; c < features.y_all.cols(); ++c) number(features.y_all(r, c));
    const RootMotion& root = features.root[r];
    number(root.heading_deg);
    number(root.d_heading_deg);
    number(root.d_ground_m.x());
    number(root.d_ground_m.y());
    number(root.height_m);
    for (int i = 0; i < 3; ++i) number(root.position_m(i));
    out << '\n';
  }
  WriteTextFile(path, out.str());
}

}  // namespace hgpt::pipeline
