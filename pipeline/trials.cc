#include "pipeline/trials.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <utility>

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

// What OtherSubjectNote says of a trial of another CMU subject, less the
// trial's name, so that trials with the same remark share one note.
struct OtherSubjectRemark {
  std::string subject;      // "07"
  std::string asf_file;     // "35.asf"
  std::string asf_subject;  // "35"
  std::string own_asf;      // "07.asf", the subject's own ASF
  bool checked = false;     // it lay beside the AMC and agrees on joints and axes
  bool operator==(const OtherSubjectRemark&) const = default;
};

// False for a trial of the ASF's own subject or a name that is not CMU's
// SS_TT; throws InputError when the subject's own ASF has other axes.
bool RemarkOnOtherSubject(const std::string& asf, const Skeleton& skeleton, const std::string& amc,
                          OtherSubjectRemark* remark) {
  namespace fs = std::filesystem;
  const std::string trial = fs::path(amc).stem().string();
  const std::string subject = CmuSubject(trial);
  const std::string asf_subject = fs::path(asf).stem().string();
  if (subject.empty() || subject == asf_subject) return false;
  const fs::path own = fs::path(amc).parent_path() / (subject + ".asf");
  remark->subject = subject;
  remark->asf_file = fs::path(asf).filename().string();
  remark->asf_subject = asf_subject;
  remark->own_asf = own.filename().string();
  if (!fs::exists(own)) return true;
  std::string difference;
  if (!SameJointsAndAxes(skeleton, ReadAsf(own.string()), &difference))
    throw InputError(amc, "belongs to " + own.string() + ", which does not match " + asf + " (" + difference +
                              "): its angles would not mean the same rotations (docs/design.md: Subjects)");
  remark->checked = true;
  return true;
}

std::string NoteFor(const std::vector<std::string>& trials, const OtherSubjectRemark& r) {
  std::string names;
  for (const std::string& t : trials) names += (names.empty() ? "" : ", ") + t;
  const bool one = trials.size() == 1;
  return names + " (subject " + r.subject + ") " + (one ? "is" : "are") + " read against " + r.asf_file + ": " +
         (one ? "its" : "their") + " joint angles drive " + r.asf_subject + "'s bones" +
         (r.checked ? "; " + r.own_asf + " has the same joints and axes"
                    : " (no " + r.own_asf + " beside " + (one ? "it" : "them") + " to check the axes)");
}

}  // namespace

std::string OtherSubjectNote(const std::string& asf, const Skeleton& skeleton, const std::string& amc) {
  OtherSubjectRemark remark;
  if (!RemarkOnOtherSubject(asf, skeleton, amc, &remark)) return "";
  return NoteFor({std::filesystem::path(amc).stem().string()}, remark);
}

std::vector<TrainingTrial> LoadTrials(const std::string& asf, const std::vector<std::string>& motions,
                                      std::vector<std::string>* notes) {
  if (motions.empty()) throw InputError("", "no motion files given");
  std::vector<TrainingTrial> trials;
  if (!asf.empty()) {
    const Skeleton skeleton = ReadAsf(asf);
    // One note per remark, naming its trials in the order given.
    std::vector<std::pair<OtherSubjectRemark, std::vector<std::string>>> remarks;
    for (const std::string& amc : motions) {
      const std::string name = std::filesystem::path(amc).stem().string();
      OtherSubjectRemark remark;
      if (RemarkOnOtherSubject(asf, skeleton, amc, &remark)) {
        auto same = std::find_if(remarks.begin(), remarks.end(), [&](const auto& r) { return r.first == remark; });
        if (same == remarks.end()) same = remarks.insert(remarks.end(), {remark, {}});
        same->second.push_back(name);
      }
      trials.push_back({name, ReadAmc(amc, skeleton)});
    }
    if (notes)
      for (const auto& [remark, names] : remarks) notes->push_back(NoteFor(names, remark));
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
  UseBoneLengthsOf(ext == ".bvh" || ext == ".BVH" ? ReadBvh(path).skeleton : ReadAsf(path), path, models);
}

void UseBoneLengthsOf(const Skeleton& body, const std::string& source, HierarchicalModelSet* models) {
  models->skeleton = WithBoneLengthsOf(models->skeleton, body, source);
  for (HierarchicalModelSet& m : models->other_motions) m.skeleton = models->skeleton;
}

}  // namespace hgpt::pipeline
