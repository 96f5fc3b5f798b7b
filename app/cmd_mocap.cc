// `hgptrack mocap info` and `hgptrack mocap convert`: look at and convert
// motion capture files (ASF/AMC, BVH) and write the feature vectors y_all
// with the root motion (docs/design.md: Data).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "pipeline/mocap_summary.h"
#include "core/common/error.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "core/mocap/extremities.h"
#include "core/mocap/features.h"

namespace hgpt::app {
namespace {

struct InfoOptions {
  std::vector<std::string> files;
  bool json = false;
  double amc_fps = 120.0;
};

struct ConvertOptions {
  std::string asf;
  std::string amc;
  std::string bvh_out;
  std::string features_out;
  double fps = 0.0;  // 0: keep the file's rate
  double amc_fps = 120.0;
  BvhWriteOptions bvh;
};

void PrintItem(const nlohmann::json& j) {
  std::printf("%s\n", j["files"].get<std::string>().c_str());
  std::printf("  skeleton:    %s\n", j["skeleton"].get<std::string>().empty() ? "(unnamed)"
                                                                              : j["skeleton"].get<std::string>().c_str());
  std::printf("  joints:      %d\n", j["joints"].get<int>());
  std::printf("  dof:         %d (%d rotational)\n", j["dof"].get<int>(), j["rotational_dof"].get<int>());
  if (j.contains("frames")) {
    std::printf("  frames:      %d\n", j["frames"].get<int>());
    std::printf("  fps:         %g\n", j["fps"].get<double>());
    std::printf("  duration:    %.3f s\n", j["duration_s"].get<double>());
  }
  if (j.contains("extremities")) {
    std::printf("  extremities:");
    for (const char* name : kExtremityNames) {
      const auto& p = j["extremities"][name];
      std::printf(" %s=%s%s", name, p["joint"].get<std::string>().c_str(), p["use_tip"].get<bool>() ? ".tip" : "");
    }
    std::printf("\n");
  } else {
    std::printf("  extremities: not found: %s\n", j["extremities_missing"].get<std::string>().c_str());
  }
}

int RunInfo(const InfoOptions& options) {
  const std::vector<MocapItem> items = LoadMocapItems(options.files, options.amc_fps);
  nlohmann::json all = nlohmann::json::array();
  for (const MocapItem& item : items) all.push_back(MocapItemJson(item));
  if (options.json) {
    std::printf("%s\n", all.dump(2).c_str());
  } else {
    for (const auto& j : all) PrintItem(j);
  }
  return 0;
}

int RunConvert(const ConvertOptions& options) {
  if (options.bvh_out.empty() && options.features_out.empty()) {
    throw OptionsError("mocap convert: give -o FILE.bvh and/or --features FILE.csv");
  }
  if (options.fps < 0.0) throw OptionsError("--fps must be >= 0 (got " + std::to_string(options.fps) + ")");
  ThrowIfInvalid(options.bvh);
  const Skeleton skeleton = ReadAsf(options.asf);
  Motion motion = ReadAmc(options.amc, skeleton, options.amc_fps);
  const int source_frames = motion.NumFrames();
  if (options.fps > 0.0) motion = Subsample(motion, options.fps);
  if (!options.bvh_out.empty()) {
    WriteBvh(motion, options.bvh_out, options.bvh);
    std::printf("wrote %s: %d frames at %g fps (from %d)\n", options.bvh_out.c_str(), motion.NumFrames(), motion.fps,
                source_frames);
  }
  if (!options.features_out.empty()) {
    const FeatureSet features = ExtractFeatures(motion);
    WriteFeaturesCsv(motion, features, options.features_out);
    std::printf("wrote %s: %d rows, %d y_all columns + root motion\n", options.features_out.c_str(),
                static_cast<int>(features.y_all.rows()), static_cast<int>(features.y_all.cols()));
  }
  return 0;
}

}  // namespace

void RegisterMocapCommands(CLI::App& app, CommandRunner* run) {
  CLI::App* mocap = app.add_subcommand("mocap", "Inspect and convert motion capture files (ASF/AMC, BVH)");
  mocap->require_subcommand(1);

  auto info = std::make_shared<InfoOptions>();
  CLI::App* info_cmd = mocap->add_subcommand(
      "info", "Print skeleton, DOF, frames, rate and extremity joints of mocap files.\n"
              "Give ASF/AMC as pairs (X.asf Y.amc [Z.amc ...]) and BVH files alone.");
  info_cmd->add_option("files", info->files, "Files: .asf followed by its .amc files, or .bvh")->required();
  info_cmd->add_flag("--json", info->json, "Machine-readable output");
  info_cmd->add_option("--amc-fps", info->amc_fps, "Frame rate of AMC files (they carry none)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  info_cmd->callback([run, info] { *run = [info] { return RunInfo(*info); }; });

  auto convert = std::make_shared<ConvertOptions>();
  CLI::App* convert_cmd = mocap->add_subcommand(
      "convert", "Convert ASF/AMC to BVH (Blender-ready, cm, ZYX channels) and/or write the\n"
                 "feature vectors y_all and root motion as CSV.");
  convert_cmd->add_option("--asf", convert->asf, "Skeleton (.asf)")->required();
  convert_cmd->add_option("--amc", convert->amc, "Motion (.amc)")->required();
  convert_cmd->add_option("-o,--output", convert->bvh_out, "BVH file to write");
  convert_cmd->add_option("--features", convert->features_out, "CSV of y_all (degrees) and root motion to write");
  convert_cmd->add_option("--fps", convert->fps, "Subsample to about this rate (keeps every k-th frame); 0 keeps all")->capture_default_str();
  convert_cmd->add_option("--amc-fps", convert->amc_fps, "Frame rate of the AMC file")->capture_default_str()->check(CLI::PositiveNumber);
  convert_cmd->add_option("--bvh-unit-m", convert->bvh.length_unit_m, "Metres per BVH length unit (0.01 = cm)")->capture_default_str();
  convert_cmd->add_option("--precision", convert->bvh.precision, "Significant digits of BVH numbers")->capture_default_str();
  convert_cmd->callback([run, convert] { *run = [convert] { return RunConvert(*convert); }; });
}

}  // namespace hgpt::app
