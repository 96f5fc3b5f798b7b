// Settings files: write -> read gives the same settings; partial files keep
// the defaults; typos, wrong types and bad values are errors naming the key.
#include "app/settings_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/common/error.h"

namespace hgpt::app {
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

}  // namespace
}  // namespace hgpt::app
