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
  const std::filesystem::path p = std::filesystem::path(data_dir.empty() ? DefaultDataDir() : data_dir) / relative;
  if (!std::filesystem::exists(p))
    throw InputError(p.string(), "data file not found (point --data at the folder holding mocap/cmu/)");
  return p.string();
}

std::string DefaultDataDir() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "hgptrack" / "assets");
  candidates.push_back(fs::path(HGPT_SOURCE_ASSETS_DIR));
  std::string looked;
  for (const fs::path& c : candidates) {
    if (fs::exists(c / "mocap" / "cmu" / "35.asf", ec)) return c.string();
    looked += (looked.empty() ? "" : ", ") + c.string();
  }
  throw InputError("assets", "no default data folder (looked in " + looked + "); give --data");
}

void UseBoneLengthsOf(const std::string& path, HierarchicalModelSet* models) {
  const std::string ext = std::filesystem::path(path).extension().string();
  const Skeleton body = ext == ".bvh" || ext == ".BVH" ? ReadBvh(path).skeleton : ReadAsf(path);
  models->skeleton = WithBoneLengthsOf(models->skeleton, body, path);
  for (HierarchicalModelSet& m : models->other_motions) m.skeleton = models->skeleton;
}

}  // namespace hgpt::pipeline
