#pragma once
// What `hgptrack mocap info` reports and `mocap convert --features` writes
// (docs/formats.md): a summary of each skeleton or motion file as JSON, and
// the feature vectors y_all with the root motion as CSV.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "core/mocap/features.h"
#include "core/mocap/skeleton.h"

namespace hgpt::pipeline {

// One reported item: a skeleton and, unless it is an ASF alone, a motion.
struct MocapItem {
  std::string files;  // "35.asf + 35_01.amc", "walk.bvh", "35.asf"
  Motion motion;
  bool has_motion = false;
};

// Reads the files in order: an ASF is the skeleton of the AMC files after it
// (an ASF followed by no AMC is an item of its own); a BVH is an item. Throws
// InputError naming the file for an unknown type or an AMC before any ASF.
std::vector<MocapItem> LoadMocapItems(const std::vector<std::string>& files, double amc_fps);

// {files, skeleton, joints, dof, rotational_dof, joint_names, frames, fps,
//  duration_s, extremities: {point: {joint, use_tip}} or extremities_missing}.
nlohmann::json MocapItemJson(const MocapItem& item);

// y_all with its column names, then the root motion (docs/design.md 2):
// frame,time_s,<y_all columns>,heading_deg,d_heading_deg,d_ground_left_m,
// d_ground_forward_m,height_m,root_x_m,root_y_m,root_z_m. InputError when the
// file cannot be written.
void WriteFeaturesCsv(const Motion& motion, const FeatureSet& features, const std::string& path);

}  // namespace hgpt::pipeline
