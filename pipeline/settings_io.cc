#include "pipeline/settings_io.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/version.h"
#include "core/tracking/tracker_fields.h"
#include "pipeline/output_files.h"
#include "vision/detector_fields.h"

namespace hgpt::pipeline {
namespace {

using nlohmann::ordered_json;
using Field = OptionField<AppSettings>;

ordered_json ToJson(const OptionValue& v) {
  struct Visitor {
    ordered_json operator()(bool b) const { return b; }
    ordered_json operator()(int i) const { return i; }
    ordered_json operator()(uint64_t u) const { return u; }
    ordered_json operator()(double d) const { return d; }
    ordered_json operator()(const std::string& s) const { return s; }
  };
  return std::visit(Visitor{}, v);
}

std::string Quoted(const std::string& path) { return "\"" + path + "\""; }

template <typename T>
T IntegerOf(const ordered_json& v, const std::string& source, const std::string& path) {
  // In range of the field: a value that does not fit is an error, never wrapped.
  const bool fits = v.is_number_unsigned() ? std::in_range<T>(v.get<uint64_t>()) : std::in_range<T>(v.get<int64_t>());
  if (!fits) throw InputError(source, Quoted(path) + " is out of range (" + v.dump() + ")");
  return v.is_number_unsigned() ? static_cast<T>(v.get<uint64_t>()) : static_cast<T>(v.get<int64_t>());
}

// The field's value in a JSON value, or an InputError naming the key.
OptionValue FromJson(const Field& f, const ordered_json& v, const std::string& source) {
  const std::string path = f.Path();
  auto wrong_type = [&] { return InputError(source, Quoted(path) + " has the wrong type (" + v.dump() + ")"); };
  switch (f.type) {
    case OptionType::kBool:
      if (!v.is_boolean()) throw wrong_type();
      return v.get<bool>();
    case OptionType::kInt:
      if (!v.is_number_integer()) throw wrong_type();
      return IntegerOf<int>(v, source, path);
    case OptionType::kUInt64:
      if (!v.is_number_integer()) throw wrong_type();
      return IntegerOf<uint64_t>(v, source, path);
    case OptionType::kDouble:
      if (!v.is_number()) throw wrong_type();
      return v.get<double>();
    case OptionType::kChoice: {
      std::string names;
      for (size_t i = 0; i < f.choices.size(); ++i)
        names += (i == 0 ? "" : i + 1 == f.choices.size() ? " or " : ", ") + Quoted(f.choices[i].name);
      if (v.is_string())
        for (const OptionChoice& c : f.choices)
          if (c.name == v.get<std::string>()) return c.name;
      throw InputError(source, Quoted(path) + " must be " + names + " (got " + v.dump() + ")");
    }
  }
  throw wrong_type();
}

AppSettings ParseSettingsDocument(const ordered_json& j, const std::string& source, const AppSettings& defaults) {
  if (!j.is_object()) throw InputError(source, "a settings file is a JSON object");
  if (const auto it = j.find("schema"); it != j.end() && *it != "hgptrack-settings")
    throw InputError(source, "schema is " + it->dump() + ", expected \"hgptrack-settings\"");
  if (const auto it = j.find("version"); it != j.end()) {
    if (!it->is_number_integer() || it->get<int>() < 1 || it->get<int>() > kSettingsVersion)
      throw InputError(source, "settings version " + it->dump() + " is not supported (this build reads 1.." +
                                   std::to_string(kSettingsVersion) + ")");
  }
  // The fields of each section, by key.
  std::map<std::string, std::map<std::string, const Field*>> sections;
  std::vector<std::string> section_order;
  for (const Field& f : SettingsFields().fields) {
    if (!sections.count(f.section)) section_order.push_back(f.section);
    sections[f.section][f.key] = &f;
  }
  AppSettings s = defaults;
  for (const auto& [name, section] : j.items()) {
    if (name == "schema" || name == "version") continue;
    if (name == "hgptrack_version") {  // the writer's build, informational (version 2)
      if (!section.is_string()) throw InputError(source, "\"hgptrack_version\" must be a string");
      continue;
    }
    const auto known = sections.find(name);
    if (known == sections.end()) {
      std::string expected;
      for (size_t i = 0; i < section_order.size(); ++i) expected += (i ? ", " : "") + section_order[i];
      throw InputError(source, "unknown section \"" + name + "\" (expected " + expected + ")");
    }
    if (!section.is_object()) throw InputError(source, "\"" + name + "\" must be an object");
    for (const auto& [key, value] : section.items()) {
      const auto field = known->second.find(key);
      if (field == known->second.end()) {
        // Keys that were renamed: say what the key is now called, since the
        // old meaning does not carry over as it was (docs/formats.md).
        static const std::map<std::string, std::string> kRenamed = {
            {"detector.background_scale",
             "; it became detector.background_height_px (the background model's height bound in rows, 0: the "
             "working size)"}};
        const auto renamed = kRenamed.find(name + "." + key);
        throw InputError(source, "unknown key " + Quoted(name + "." + key) +
                                     (renamed == kRenamed.end() ? std::string() : renamed->second));
      }
      field->second->set(s, FromJson(*field->second, value, source));
    }
  }
  std::string error;
  if (!s.Check(&error)) throw InputError(source, error);
  return s;
}

}  // namespace

bool AppSettings::Check(std::string* error) const {
  std::string sub;
  if (!tracker.Check(&sub)) {
    if (error) *error = "tracker: " + sub;
    return false;
  }
  if (!detector.Check(&sub)) {
    if (error) *error = "detector: " + sub;
    return false;
  }
  return true;
}

const OptionTable<AppSettings>& SettingsFields() {
  static const OptionTable<AppSettings> table = [] {
    OptionTable<AppSettings> t;
    AppendOptionFields(TrackerFields(), [](auto& s) -> auto& { return s.tracker; }, &t);
    AppendOptionFields(vision::DetectorFields(), [](auto& s) -> auto& { return s.detector; }, &t);
    return t;
  }();
  return table;
}

AppSettings DetectorInputDefaults() {
  AppSettings s;
  s.tracker.pelvis_anchor = false;
  s.tracker.likelihood.sigma_px = 12.0;
  // docs/design.md: Sigma in body heights: the detector's errors grow with
  // the body (intel clip 0.057 of the height on average, vtest 0.098).
  s.tracker.sigma_height_fraction = 0.05;
  return s;
}

AppSettings TrackCommandDefaults(bool detector_input) {
  AppSettings s = detector_input ? DetectorInputDefaults() : AppSettings{};
  s.tracker.auto_view.enabled = true;
  s.tracker.motion_cue.enabled = true;
  return s;
}

void SetTypedView(ExplicitSettings* given, double theta_deg, double phi_deg) {
  given->Set("view_prior.theta_deg", theta_deg);
  given->Set("view_prior.phi_deg", phi_deg);
  given->Set("view_prior.automatic", false);
}

void SetTargetPoint(ExplicitSettings* given, double x_px, double y_px) {
  given->Set("detector.target_x_px", x_px);
  given->Set("detector.target_y_px", y_px);
}

std::string FormatSettingsJson(const AppSettings& s) {
  ordered_json j;
  j["schema"] = "hgptrack-settings";
  j["version"] = kSettingsVersion;
  j["hgptrack_version"] = BuildVersion();
  for (const Field& f : SettingsFields().fields) j[f.section][f.key] = ToJson(f.get(s));
  return j.dump(2) + "\n";
}

AppSettings ParseSettingsJson(const std::string& text, const std::string& source, const AppSettings& defaults) {
  ordered_json j;
  try {
    j = ordered_json::parse(text);
  } catch (const ordered_json::exception& e) {  // parse_error, or out_of_range for a number too large
    throw InputError(source, "not valid JSON (" + std::string(e.what()) + ")");
  }
  try {
    return ParseSettingsDocument(j, source, defaults);
  } catch (const ordered_json::exception& e) {
    throw InputError(source, "bad settings file: " + std::string(e.what()));
  }
}

void SaveSettings(const AppSettings& settings, const std::string& path) {
  // Atomically (core/common/atomic_file.h): the GUI's Save never leaves half
  // a settings file where a good one was.
  MakeParentDirectories(path);
  WriteFileAtomically(path, FormatSettingsJson(settings));
}

AppSettings LoadSettings(const std::string& path, const AppSettings& defaults) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSettingsJson(text.str(), path, defaults);
}

void ExplicitSettings::Set(const std::string& path, const OptionValue& value) {
  const Field* f = SettingsFields().Find(path);
  if (!f) throw std::invalid_argument("ExplicitSettings: no settings field " + path);
  f->set(values, value);
  given.push_back(path);
}

AppSettings ResolveSettings(const AppSettings& defaults, const std::string& settings_path,
                            const ExplicitSettings& explicit_settings) {
  AppSettings s = settings_path.empty() ? defaults : LoadSettings(settings_path, defaults);
  for (const std::string& path : explicit_settings.given) {
    const Field* f = SettingsFields().Find(path);
    if (!f) throw std::invalid_argument("ResolveSettings: no settings field " + path);
    CopyOptionField(*f, explicit_settings.values, &s);
  }
  ThrowIfInvalid(s);
  return s;
}

}  // namespace hgpt::pipeline
