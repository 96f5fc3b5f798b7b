// `hgptrack model info FILE`: what a model set file holds - its motions,
// their trials and frames, the view grid and how far each motion's view
// models are trained, and how the GPDMs' optimisation ended.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands.h"
#include "core/gp/model_archive.h"
#include "core/tracking/model_set_io.h"

namespace hgpt::app {
namespace {

struct ModelInfoArgs {
  std::string file;
  bool json = false;
};

nlohmann::json GpdmJson(const GpdmModel& m) {
  const GpdmTrainingSummary& t = m.training();
  return {{"frames", m.NumFrames()},       {"data_dim", m.DataDim()},   {"latent_dim", m.LatentDim()},
          {"objective", t.objective},      {"iterations", t.iterations}, {"stop", StopReasonName(t.reason)},
          {"smoothness", m.LatentSmoothness()}};
}

int RunModelInfo(const ModelInfoArgs& a) {
  const ModelArchive archive = ModelArchive::Load(a.file);
  const HierarchicalModelSet set = ModelSetFromArchive(archive, a.file);
  PartialAnglesModel partial;
  const bool has_partial = FindPartialAnglesModel(archive, a.file, &partial);
  std::string version;
  for (const auto& [k, v] : archive.settings())
    if (k == "model_set_version") version = v;
  nlohmann::json doc;
  doc["format"] = "hgptrack-model-info";
  doc["version"] = 1;
  doc["file"] = a.file;
  doc["bytes"] = std::filesystem::file_size(a.file);
  doc["model_set_version"] = version;
  doc["hgptrack_version"] = set.hgptrack_version;
  doc["fps"] = set.fps;
  doc["skeleton"] = {{"name", set.skeleton.name()}, {"joints", set.skeleton.NumJoints()},
                     {"channels", set.skeleton.NumChannels()}};
  doc["columns"] = set.layout.names.size();
  const ViewGridOptions& g = set.grid_options;
  doc["grid"] = {{"theta_step_deg", g.theta_step_deg}, {"theta_offset_deg", g.theta_offset_deg},
                 {"phi_step_deg", g.phi_step_deg},     {"phi_min_deg", g.phi_min_deg},
                 {"phi_max_deg", g.phi_max_deg},       {"views", set.grid().Size()}};
  doc["motions"] = nlohmann::json::array();
  for (int m = 0; m < set.NumMotions(); ++m) {
    const HierarchicalModelSet& motion = set.MotionModels(m);
    int at_limit = 0;
    for (const ViewModel& v : motion.views)
      at_limit += !v.gpdm.empty() && v.gpdm.training().reason == StopReason::kMaxIterations;
    nlohmann::json trials = nlohmann::json::array();
    for (size_t i = 0; i < motion.trial_names.size(); ++i)
      trials.push_back({{"name", motion.trial_names[i]}, {"frames", motion.sequence_lengths.at(i)}});
    doc["motions"].push_back({{"label", motion.motion_label},
                              {"trials", trials},
                              {"frames", motion.NumFrames()},
                              {"full_gpdm", GpdmJson(motion.full)},
                              {"views_trained", motion.NumTrainedViews()},
                              {"views_stopped_at_iteration_limit", at_limit}});
  }
  if (has_partial) doc["partial_angles_gpdm"] = GpdmJson(partial.gpdm);
  if (a.json) {
    std::printf("%s\n", doc.dump(1).c_str());
    return 0;
  }
  std::printf("model set      %s (%.2f MB, version %s, written by hgptrack %s)\n", a.file.c_str(),
              doc["bytes"].get<double>() / 1048576.0, version.c_str(),
              set.hgptrack_version.empty() ? "of unknown version" : set.hgptrack_version.c_str());
  std::printf("skeleton       %s, %d joints, %d channels; %zu feature columns at %.1f fps\n", set.skeleton.name().c_str(),
              set.skeleton.NumJoints(), set.skeleton.NumChannels(), set.layout.names.size(), set.fps);
  std::printf("view grid      theta every %g deg from %g, phi %g..%g every %g deg: %d views\n", g.theta_step_deg,
              g.theta_offset_deg, g.phi_min_deg, g.phi_max_deg, g.phi_step_deg, set.grid().Size());
  for (int m = 0; m < set.NumMotions(); ++m) {
    const HierarchicalModelSet& motion = set.MotionModels(m);
    std::string trials;
    for (size_t i = 0; i < motion.trial_names.size(); ++i)
      trials += (i ? ", " : "") + motion.trial_names[i] + " (" + std::to_string(motion.sequence_lengths.at(i)) + ")";
    const GpdmTrainingSummary& t = motion.full.training();
    std::printf("motion %-7s %d frames from %s\n", motion.motion_label.c_str(), motion.NumFrames(), trials.c_str());
    std::printf("               full-body GPDM: objective %.6g, %d iterations (%s), smoothness %.3f; views trained %d of %d\n",
                t.objective, t.iterations, StopReasonName(t.reason).c_str(), motion.full.LatentSmoothness(),
                motion.NumTrainedViews(), set.grid().Size());
  }
  if (has_partial)
    std::printf("extremity-angle GPDM (paper 4.1): %d columns, %d frames\n", partial.gpdm.DataDim(),
                partial.gpdm.NumFrames());
  return 0;
}

}  // namespace

void RegisterModelCommands(CLI::App& app, CommandRunner* run) {
  CLI::App* model = app.add_subcommand("model", "Look at model set files");
  model->require_subcommand(1);
  auto args = std::make_shared<ModelInfoArgs>();
  CLI::App* info = model->add_subcommand("info", "Print what a model set holds: motions, trials, view grid, training");
  info->add_option("file", args->file, "model set file (.hgpm)")->required()->check(CLI::ExistingFile);
  info->add_flag("--json", args->json, "machine-readable output (docs/formats.md: Model info)");
  info->callback([run, args] { *run = [args] { return RunModelInfo(*args); }; });
}

}  // namespace hgpt::app
