#include "pipeline/trials.h"

#include <cctype>
#include <filesystem>

#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"

namespace hgpt::pipeline {

namespace {

// "07" for "07_02" (CMU's SS_TT, digits), "" otherwise.
std::string CmuSubject(const std::string& trial) {
  const size_t u = trial.find('_');
  if (u == 0 || u == std::string::npos || u + 1 == trial.size()) return "";
  for (size_t i = 0; i < trial.size(); ++i)
    if (i != u && !std::isdigit(static_cast<unsigned char>(trial[i]))) return "";
  return trial.substr(0, u);
}

}  // namespace

std::string OtherSubjectNote(const std::string& asf, const Skeleton& skeleton, const std::string& amc) {
  namespace fs = std::filesystem;
  const std::string trial = fs::path(amc).stem().string();
  const std::string subject = CmuSubject(trial);
  const std::string asf_subject = fs::path(asf).stem().string();
  if (subject.empty() || subject == asf_subject) return "";
  const fs::path own = fs::path(amc).parent_path() / (subject + ".asf");
  const std::string base = trial + " (subject " + subject + ") is read against " + fs::path(asf).filename().string() +
                           ": its joint angles drive " + asf_subject + "'s bones";
  if (!fs::exists(own)) return base + " (no " + own.filename().string() + " beside it to check the axes)";
  std::string difference;
  if (!SameJointsAndAxes(skeleton, ReadAsf(own.string()), &difference))
    throw InputError(amc, "belongs to " + own.string() + ", which does not match " + asf + " (" + difference +
                              "): its angles would not mean the same rotations (docs/design.md: Subjects)");
  return base + "; " + own.filename().string() + " has the same joints and axes";
}

std::vector<TrainingTrial> LoadTrials(const std::string& asf, const std::vector<std::string>& motions,
                                      std::vector<std::string>* notes) {
  if (motions.empty()) throw InputError("", "no motion files given");
  std::vector<TrainingTrial> trials;
  if (!asf.empty()) {
    const Skeleton skeleton = ReadAsf(asf);
    for (const std::string& amc : motions) {
      const std::string note = OtherSubjectNote(asf, skeleton, amc);
      if (!note.empty() && notes) notes->push_back(note);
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
  namespace fs = std::filesystem;
  const std::string dirs = data_dir.empty() ? DefaultDataDir() : data_dir;
  std::vector<std::string> folders;
  for (size_t start = 0;;) {
    const size_t colon = dirs.find(':', start);
    folders.push_back(dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (folders.back().empty())
      throw InputError("--data", "'" + dirs + "' has an empty folder in its ':'-separated list");
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  std::string looked;
  for (const std::string& dir : folders) {
    const fs::path p = fs::path(dir) / relative;
    if (fs::exists(p)) return p.string();
    looked += (looked.empty() ? "" : ", ") + p.string();
  }
  if (folders.size() == 1)
    throw InputError(looked, "data file not found (point --data at the folder holding mocap/cmu/)");
  throw InputError(relative, "data file not found in any --data folder (looked at " + looked + ")");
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
