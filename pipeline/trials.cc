#include "pipeline/trials.h"

#include <filesystem>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"

namespace hgpt::pipeline {

std::vector<TrainingTrial> LoadTrials(const std::string& asf, const std::vector<std::string>& motions) {
  if (motions.empty()) throw InputError("", "no motion files given");
  std::vector<TrainingTrial> trials;
  if (!asf.empty()) {
    const Skeleton skeleton = ReadAsf(asf);
    for (const std::string& amc : motions) {
      trials.push_back({std::filesystem::path(amc).stem().string(), ReadAmc(amc, skeleton)});
    }
  } else {
    for (const std::string& bvh : motions) {
      trials.push_back({std::filesystem::path(bvh).stem().string(), ReadBvh(bvh)});
    }
  }
  return trials;
}

std::string DataFile(const std::string& data_dir, const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(data_dir) / relative;
  if (!std::filesystem::exists(p))
    throw InputError(p.string(), "data file not found (point --data at the folder holding mocap/cmu/)");
  return p.string();
}

}  // namespace hgpt::pipeline
