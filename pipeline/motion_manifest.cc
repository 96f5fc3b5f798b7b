#include "pipeline/motion_manifest.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.h"
#include "core/common/input_limits.h"
#include "pipeline/trials.h"
#include "vision/io/text_fields.h"

namespace hgpt::pipeline {
namespace {

// Most motions and trials per motion a manifest may name (docs/formats.md:
// Size limits).
constexpr size_t kMaxManifestMotions = 64;
constexpr size_t kMaxManifestTrials = 4096;

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

void CheckLabel(const std::string& label, const std::string& where) {
  if (label.empty()) throw InputError(where, "a motion label is empty");
  for (char c : label) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) throw InputError(where, "motion label '" + label.substr(0, 40) + "' may hold only letters, digits, _ and -");
  }
}

}  // namespace

bool ParseMotionSpec(const std::string& value, const std::string& where, MotionSpec* spec) {
  const size_t eq = value.find('=');
  if (eq == std::string::npos) return false;
  MotionSpec out;
  out.label = Trim(value.substr(0, eq));
  CheckLabel(out.label, where);
  std::stringstream list(value.substr(eq + 1));
  std::string item;
  while (std::getline(list, item, ',')) {
    item = Trim(item);
    if (item.empty()) throw InputError(where, "motion '" + out.label + "' has an empty trial name in '" + value + "'");
    out.trials.push_back(item);
  }
  if (out.trials.empty()) throw InputError(where, "motion '" + out.label + "' has no trials");
  *spec = std::move(out);
  return true;
}

MotionManifest ParseMotionManifest(const std::string& text, const std::string& source) {
  // A syntax error placed on its line, a number too large for a double
  // refused (vision/io/text_fields.h).
  const nlohmann::json doc = vision::ParseJsonText(text, source);
  const auto fail = [&](const std::string& what) { throw InputError(source, what); };
  if (!doc.is_object()) fail("a motion manifest is a JSON object");
  if (!doc.contains("format") || doc["format"] != "hgptrack-motions")
    fail("\"format\" must be \"hgptrack-motions\" (docs/formats.md: Motion manifest)");
  if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int64_t>() != 1)
    fail("\"version\" must be 1");
  MotionManifest m;
  if (doc.contains("asf")) {
    if (!doc["asf"].is_string() || doc["asf"].get<std::string>().empty()) fail("\"asf\" must be a file name");
    m.asf = doc["asf"].get<std::string>();
  }
  if (!doc.contains("motions") || !doc["motions"].is_array() || doc["motions"].empty())
    fail("\"motions\" must be a non-empty array of {\"label\": ..., \"trials\": [...]}");
  if (doc["motions"].size() > kMaxManifestMotions)
    fail(LimitText("motions", kMaxManifestMotions, "motions"));
  for (size_t i = 0; i < doc["motions"].size(); ++i) {
    const nlohmann::json& e = doc["motions"][i];
    const std::string where = "motions[" + std::to_string(i) + "]";
    if (!e.is_object() || !e.contains("label") || !e["label"].is_string())
      fail(where + " needs a \"label\" string");
    MotionSpec spec;
    spec.label = e["label"].get<std::string>();
    try {
      CheckLabel(spec.label, where);
    } catch (const InputError& err) {
      fail(err.what());
    }
    if (!e.contains("trials") || !e["trials"].is_array() || e["trials"].empty())
      fail(where + " (motion '" + spec.label + "') needs a non-empty \"trials\" array");
    if (e["trials"].size() > kMaxManifestTrials) fail(where + ": " + LimitText("trials", kMaxManifestTrials, "trials"));
    for (const nlohmann::json& t : e["trials"]) {
      if (!t.is_string() || t.get<std::string>().empty())
        fail(where + " (motion '" + spec.label + "') has a trial that is not a non-empty string");
      spec.trials.push_back(t.get<std::string>());
    }
    for (const MotionSpec& other : m.motions)
      if (other.label == spec.label) fail(where + ": motion label '" + spec.label + "' is used twice");
    m.motions.push_back(std::move(spec));
  }
  return m;
}

MotionManifest ReadMotionManifest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the motion manifest");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (static_cast<int64_t>(text.size()) > kMaxTextInputBytes)
    throw InputError(path, LimitText("the file", kMaxTextInputBytes, "bytes"));
  MotionManifest m = ParseMotionManifest(text, path);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const auto relative = [&](const std::string& p) {
    return std::filesystem::path(p).is_absolute() ? p : (dir / p).string();
  };
  if (!m.asf.empty()) m.asf = relative(m.asf);
  for (MotionSpec& spec : m.motions)
    for (std::string& t : spec.trials)
      if (t.find('/') != std::string::npos || t.find('.') != std::string::npos) t = relative(t);
  return m;
}

std::string ResolveTrialFile(const std::string& item, const std::string& asf) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(item, ec)) return item;
  std::string looked = item;
  if (!asf.empty()) {
    const std::filesystem::path p = std::filesystem::path(asf).parent_path() / (item + ".amc");
    if (std::filesystem::is_regular_file(p, ec)) return p.string();
    looked += ", " + p.string();
  } else {
    const std::string p = item + ".bvh";
    if (std::filesystem::is_regular_file(p, ec)) return p;
    looked += ", " + p;
  }
  throw InputError(item, "unknown trial: no such file (looked at " + looked + ")");
}

std::vector<MotionGroup> LoadMotionGroups(const MotionManifest& manifest, const std::string& source,
                                          std::vector<std::string>* notes) {
  if (manifest.motions.empty()) throw InputError(source, "no motions to train");
  std::vector<MotionGroup> groups;
  for (const MotionSpec& spec : manifest.motions) {
    for (const MotionGroup& g : groups)
      if (g.label == spec.label) throw InputError(source, "motion label '" + spec.label + "' is used twice");
    if (spec.trials.empty()) throw InputError(source, "motion '" + spec.label + "' has no trials");
    std::vector<std::string> files;
    for (const std::string& t : spec.trials) files.push_back(ResolveTrialFile(t, manifest.asf));
    groups.push_back({spec.label, LoadTrials(manifest.asf, files, notes)});
  }
  // Every motion of a set shares one skeleton (TrainMotionSet checks the
  // channel count; here the message names the motions).
  for (size_t g = 1; g < groups.size(); ++g) {
    const Skeleton& a = groups[0].trials.front().motion.skeleton;
    const Skeleton& b = groups[g].trials.front().motion.skeleton;
    if (a.NumJoints() != b.NumJoints() || a.NumChannels() != b.NumChannels())
      throw InputError(source, "motions '" + groups[0].label + "' and '" + groups[g].label +
                                   "' are on different skeletons (one ASF or BVH skeleton for every motion)");
  }
  return groups;
}

}  // namespace hgpt::pipeline
