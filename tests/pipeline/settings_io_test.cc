// Settings files: write -> read gives the same settings; partial files keep
// the defaults; typos, wrong types and bad values are errors naming the key.
#include "pipeline/settings_io.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include "app/option_cli.h"
#include "core/common/error.h"
#include "core/common/version.h"

namespace hgpt::pipeline {
namespace {

AppSettings NonDefault() {
  AppSettings s;
  s.tracker.num_particles = 321;
  s.tracker.seed = 77;
  s.tracker.latent_noise = 0.75;
  s.tracker.view_noise_deg = 3.5;
  s.tracker.scale_noise = 0.05;
  s.tracker.likelihood.sigma_px = 9.25;
  s.tracker.likelihood.swap_feet = false;
  s.tracker.fixed_view = true;
  s.tracker.focal_px = 579.5;
  s.tracker.initial_view = {90.0, 10.0};
  s.tracker.initial_view_spread_deg = 25.0;
  s.detector.background_method = vision::BackgroundMethod::kKnn;
  s.detector.mog2_var_threshold = 22.5;
  s.detector.min_blob_area_px = 1234.0;
  s.detector.warmup_frames = 12;
  s.detector.pelvis_height_fraction = 0.5;
  return s;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseSettingsJson(text, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SettingsIo, RoundTripThroughFile) {
  const AppSettings s = NonDefault();
  const std::string path = (std::filesystem::temp_directory_path() / "hgpt_settings_io_test.json").string();
  SaveSettings(s, path);
  const AppSettings r = LoadSettings(path);
  std::filesystem::remove(path);
  EXPECT_EQ(FormatSettingsJson(r), FormatSettingsJson(s));
  EXPECT_EQ(r.tracker.num_particles, 321);
  EXPECT_EQ(r.tracker.seed, 77u);
  EXPECT_DOUBLE_EQ(r.tracker.likelihood.sigma_px, 9.25);
  EXPECT_FALSE(r.tracker.likelihood.swap_feet);
  EXPECT_TRUE(r.tracker.fixed_view);
  EXPECT_DOUBLE_EQ(r.tracker.initial_view.theta_deg, 90.0);
  EXPECT_DOUBLE_EQ(r.tracker.initial_view_spread_deg, 25.0);
  EXPECT_EQ(r.detector.background_method, vision::BackgroundMethod::kKnn);
  EXPECT_DOUBLE_EQ(r.detector.min_blob_area_px, 1234.0);
  EXPECT_EQ(r.detector.warmup_frames, 12);
}

TEST(SettingsIo, RecordsTheWritersBuildAndReadsVersion1Files) {
  const nlohmann::json j = nlohmann::json::parse(FormatSettingsJson(AppSettings()));
  EXPECT_EQ(j.at("version"), kSettingsVersion);
  EXPECT_EQ(j.at("hgptrack_version"), BuildVersion());
  EXPECT_EQ(ParseSettingsJson(R"({"version": 1, "tracker": {"num_particles": 7}})", "v1.json").tracker.num_particles, 7);
  EXPECT_EQ(ParseSettingsJson(R"j({"hgptrack_version": "0.0.9 (no git)"})j", "s.json").tracker.num_particles,
            AppSettings().tracker.num_particles);
  EXPECT_NE(ErrorOf(R"({"hgptrack_version": 3})").find("s.json: \"hgptrack_version\" must be a string"),
            std::string::npos);
}

TEST(SettingsIo, MissingKeysKeepTheGivenDefaults) {
  const AppSettings defaults = NonDefault();
  const AppSettings r = ParseSettingsJson(R"({"tracker": {"num_particles": 50}, "view_prior": {"phi_deg": -5}})",
                                          "s.json", defaults);
  EXPECT_EQ(r.tracker.num_particles, 50);
  EXPECT_DOUBLE_EQ(r.tracker.initial_view.phi_deg, -5.0);
  EXPECT_DOUBLE_EQ(r.tracker.initial_view.theta_deg, 90.0);
  EXPECT_DOUBLE_EQ(r.tracker.latent_noise, 0.75);
  EXPECT_DOUBLE_EQ(r.detector.min_blob_area_px, 1234.0);
}

TEST(SettingsIo, BadInputNamesFileAndKey) {
  EXPECT_NE(ErrorOf(R"({"tracker": {"num_particle": 50}})").find("s.json: unknown key \"tracker.num_particle\""),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"detector": {"background_scale": 0.5}})")
                .find("s.json: unknown key \"detector.background_scale\"; it became detector.background_height_px"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"tracker": {"num_particles": "many"}})").find("\"tracker.num_particles\" has the wrong type"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"tracker": {"num_particles": 0}})").find("num_particles"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"detector": {"background_method": "gmm"}})").find("\"detector.background_method\""),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"trackers": {}})").find("unknown section \"trackers\""), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 99})").find("version 99"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"schema": "hgptrack-points"})").find("schema"), std::string::npos);
  EXPECT_NE(ErrorOf("{not json").find("s.json: not valid JSON"), std::string::npos);
  // An integer that does not fit its field is an error, not a wrapped value.
  EXPECT_NE(ErrorOf(R"({"tracker": {"num_particles": 4294967396}})").find("num_particles"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"tracker": {"seed": -1}})").find("seed"), std::string::npos);
  // A number beyond double: nlohmann throws out_of_range, not parse_error (found by fuzz_settings).
  EXPECT_NE(ErrorOf(R"({"tracker": {"seed": 8282222354062110000000000e828222235406211}})").find("s.json: not valid JSON"),
            std::string::npos);
  EXPECT_THROW(LoadSettings("/nonexistent/settings.json"), InputError);
}


// Every field of the table set away from its default, to a value Check()
// accepts: an independent value per field, so a field the reader or the
// writer drops or swaps shows.
AppSettings EveryFieldChanged() {
  AppSettings s;
  for (const auto& f : SettingsFields().fields) {
    const OptionValue v = f.get(s);
    if (const bool* b = std::get_if<bool>(&v)) f.set(s, !*b);
    else if (const int* i = std::get_if<int>(&v)) f.set(s, *i + 2);
    else if (const uint64_t* u = std::get_if<uint64_t>(&v)) f.set(s, *u + 2);
    else if (const double* d = std::get_if<double>(&v)) f.set(s, *d > 0.0 ? *d * 0.9 : 0.5);
    else if (const std::string* c = std::get_if<std::string>(&v)) {
      for (const OptionChoice& choice : f.choices)
        if (choice.name != *c) f.set(s, choice.name);
    }
  }
  return s;
}

void ExpectSameFields(const AppSettings& a, const AppSettings& b) {
  for (const auto& f : SettingsFields().fields) {
    const OptionValue va = f.get(a), vb = f.get(b);
    if (std::holds_alternative<double>(va))
      EXPECT_DOUBLE_EQ(std::get<double>(va), std::get<double>(vb)) << f.Path();
    else
      EXPECT_EQ(va, vb) << f.Path();
  }
}

TEST(SettingsFields, EveryFieldIsWrittenAndReadBack) {
  const AppSettings changed = EveryFieldChanged();
  std::string error;
  ASSERT_TRUE(changed.Check(&error)) << error;
  const AppSettings defaults;
  for (const auto& f : SettingsFields().fields) EXPECT_NE(f.get(changed), f.get(defaults)) << f.Path();
  const std::string text = FormatSettingsJson(changed);
  const nlohmann::json j = nlohmann::json::parse(text);
  for (const auto& f : SettingsFields().fields) EXPECT_TRUE(j[f.section].contains(f.key)) << f.Path();
  const AppSettings back = ParseSettingsJson(text, "every.json");
  ExpectSameFields(back, changed);
  EXPECT_EQ(FormatSettingsJson(back), text);
}

// pelvis_anchor was on the command line only, so the GUI's Save lost it.
TEST(SettingsFields, PelvisAnchorIsSaved) {
  AppSettings s;
  s.tracker.pelvis_anchor = false;
  EXPECT_FALSE(ParseSettingsJson(FormatSettingsJson(s), "a.json").tracker.pelvis_anchor);
  s.tracker.pelvis_anchor = true;
  EXPECT_TRUE(ParseSettingsJson(FormatSettingsJson(s), "a.json").tracker.pelvis_anchor);
}

// Every field with a flag is on the command line, and an explicit value wins
// over the settings file, which wins over the defaults.
TEST(SettingsFields, EveryFlaggedFieldIsOnTheCommandLine) {
  const AppSettings changed = EveryFieldChanged();
  CLI::App app("test");
  app::SettingsFlags flags(&app, AppSettings{}, {"tracker", "view_prior", "detector"});
  std::vector<std::string> args;
  std::vector<std::string> flagged;
  for (const auto& f : SettingsFields().fields) {
    if (f.flag.empty()) continue;
    ASSERT_NE(flags.OptionOf(f.Path()), nullptr) << f.Path();
    args.push_back("--" + f.flag + "=" + FormatOptionValue(f.get(changed)));
    flagged.push_back(f.Path());
  }
  EXPECT_GT(flagged.size(), 40u);
  std::vector<const char*> argv = {"test"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  const ExplicitSettings given = flags.Explicit();
  EXPECT_EQ(given.given, flagged);
  // The file sets every field to its default; the command line still wins.
  const std::string path = (std::filesystem::temp_directory_path() / "hgpt_settings_fields_test.json").string();
  SaveSettings(AppSettings{}, path);
  const AppSettings resolved = ResolveSettings(AppSettings{}, path, given);
  std::filesystem::remove(path);
  for (const auto& f : SettingsFields().fields) {
    if (f.flag.empty()) continue;
    const OptionValue got = f.get(resolved), want = f.get(changed);
    if (std::holds_alternative<double>(want))
      EXPECT_DOUBLE_EQ(std::get<double>(got), std::get<double>(want)) << f.Path();
    else
      EXPECT_EQ(got, want) << f.Path();
  }
}

TEST(SettingsFields, PrecedenceDefaultsFileCommandLine) {
  AppSettings defaults;
  defaults.tracker.num_particles = 11;
  defaults.tracker.seed = 5;
  defaults.tracker.latent_noise = 0.25;
  const std::string path = (std::filesystem::temp_directory_path() / "hgpt_settings_precedence.json").string();
  {
    std::ofstream out(path);
    out << R"({"tracker": {"num_particles": 22, "seed": 6}})";
  }
  ExplicitSettings given;
  given.Set("tracker.num_particles", 33);
  const AppSettings r = ResolveSettings(defaults, path, given);
  std::filesystem::remove(path);
  EXPECT_EQ(r.tracker.num_particles, 33);   // command line
  EXPECT_EQ(r.tracker.seed, 6u);            // file
  EXPECT_DOUBLE_EQ(r.tracker.latent_noise, 0.25);  // defaults
  EXPECT_THROW(given.Set("tracker.no_such_field", 1), std::invalid_argument);
  EXPECT_THROW(given.Set("tracker.num_particles", 1.5), std::invalid_argument);
  ExplicitSettings bad;
  bad.Set("tracker.num_particles", 0);
  EXPECT_THROW(ResolveSettings(AppSettings{}, "", bad), OptionsError);
}

// The fuzz target's seeds are settings files a user could write: all accepted
// but the ones named for the error they hold.
TEST(SettingsFields, FuzzSeedsParse) {
  const std::filesystem::path dir = std::filesystem::path(HGPT_SOURCE_DIR) / "tests/fuzz/corpus/settings";
  int good = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (name == "full.json" || name == "version2.json") {
      EXPECT_NO_THROW(ParseSettingsJson(text.str(), name)) << name;
      ++good;
    } else {
      EXPECT_THROW(ParseSettingsJson(text.str(), name), InputError) << name;
    }
  }
  EXPECT_EQ(good, 2);
}

TEST(SettingsIo, TrackAndEvalVideoStartFromTheSameDefaults) {
  // docs/design.md 4.1: no view typed in means the automatic start and the
  // motion cue, on the detector-input likelihood for a video.
  const AppSettings video = TrackCommandDefaults(true);
  EXPECT_TRUE(video.tracker.auto_view.enabled);
  EXPECT_TRUE(video.tracker.motion_cue.enabled);
  EXPECT_FALSE(video.tracker.pelvis_anchor);
  EXPECT_EQ(video.tracker.likelihood.sigma_px, DetectorInputDefaults().tracker.likelihood.sigma_px);
  const AppSettings points = TrackCommandDefaults(false);
  EXPECT_TRUE(points.tracker.auto_view.enabled);
  EXPECT_EQ(points.tracker.pelvis_anchor, AppSettings{}.tracker.pelvis_anchor);
  // A typed-in view is the prior's centre and turns the automatic start off;
  // the motion cue stays.
  ExplicitSettings given;
  SetTypedView(&given, 120.0, 15.0);
  const AppSettings typed = ResolveSettings(video, "", given);
  EXPECT_FALSE(typed.tracker.auto_view.enabled);
  EXPECT_TRUE(typed.tracker.motion_cue.enabled);
  EXPECT_EQ(typed.tracker.initial_view.theta_deg, 120.0);
  EXPECT_EQ(typed.tracker.initial_view.phi_deg, 15.0);
}

}  // namespace
}  // namespace hgpt::pipeline
