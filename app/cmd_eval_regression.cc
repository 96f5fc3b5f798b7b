// hgptrack eval regression: the paper's regression experiment E1 (paper
// 4.1.3, Fig. 2 and 3): lifting partial latent points (extremity joint angles)
// to the full-body latent space with linear, RBF and linear + RBF GP
// regression, printed beside the paper's figures, written as JSON and drawn
// as latent-trajectory panels.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/option_cli.h"
#include "pipeline/output_files.h"
#include "pipeline/latent_plot.h"
#include "pipeline/regression_report.h"
#include "app/progress_bar.h"
#include "pipeline/trials.h"
#include "core/common/version.h"
#include "core/common/error.h"
#include "core/eval/regression_eval.h"
#include "core/mocap/asf_amc.h"

namespace hgpt::app {
namespace {

struct EvalRegressionArgs {
  std::string data;  // empty: DefaultDataDir(), the repository's assets/
  std::string walk = "35_01";
  std::string jog = "35_17";
  bool no_jog = false;
  double fps = 30.0;
  int iterations = 400;
  bool balanced = false;
  bool subtract_mean = false;
  int start_frame = 0;
  int frames = 30;
  uint64_t seed = 1;
  std::string init = "pca";
  double init_noise = 0.5;
  std::string json = "out/eval_regression.json";
  std::string png = "out/eval_regression.png";
  bool quick = false;
  bool quiet = false;
};

int RunEvalRegression(EvalRegressionArgs a) {
  PartialLatentInit init = PartialLatentInit::kPca;
  if (!PartialLatentInitFromName(a.init, &init)) throw OptionsError("--init: unknown initialisation '" + a.init + "'");
  RegressionEvalOptions o;
  o.fps = a.fps;
  o.full_gpdm.minimize.max_iterations = a.quick ? std::min(a.iterations, 80) : a.iterations;
  o.partial_gpdm.minimize.max_iterations = o.full_gpdm.minimize.max_iterations;
  o.full_gpdm.balanced = o.partial_gpdm.balanced = a.balanced;
  o.full_gpdm.seed = a.seed;
  o.init_seed = a.seed;
  o.partial_init = init;
  o.partial_init_noise = a.init_noise;
  o.regression.seed = a.seed;
  o.regression.subtract_mean = a.subtract_mean;
  if (a.quick) {
    o.regression.num_restarts = 1;
    o.regression.minimize.max_iterations = 150;
  }
  o.start_frame = a.start_frame;
  o.num_frames = a.frames;
  ThrowIfInvalid(o);

  const std::string asf = DataFile(a.data, "mocap/cmu/35.asf");
  const Skeleton skeleton = ReadAsf(asf);
  std::vector<std::pair<std::string, std::string>> motions = {{"walk", a.walk}};
  if (!a.no_jog) motions.push_back({"jog", a.jog});

  ProgressBar bar(a.quiet);
  std::vector<MotionRun> runs;
  for (const auto& [label, trial] : motions) {
    const std::string amc = DataFile(a.data, "mocap/cmu/" + trial + ".amc");
    const Motion motion = ReadAmc(amc, skeleton);
    runs.push_back({label, trial, RunRegressionEval(motion, amc, o, bar.Callback())});
    bar.Finish();
  }

  std::printf("\nE1 (paper 4.1.3, Fig. 3): %d simulated frames from training frame %d, partial init %s\n",
              a.frames, a.start_frame, a.init.c_str());
  std::printf("%-6s %-7s %-12s %10s %12s %10s %8s\n", "motion", "trial", "kernel", "RMS [deg]", "paper [deg]",
              "lift RMS", "fit [s]");
  for (const MotionRun& run : runs) {
    for (const RegressionKernelResult& row : run.result.rows) {
      char paper[16] = "-";
      if (run.label == "walk" && std::isfinite(row.paper_rms_error_deg))
        std::snprintf(paper, sizeof(paper), "%.1f", row.paper_rms_error_deg);
      std::printf("%-6s %-7s %-12s %10.2f %12s %10.4f %8.2f\n", run.label.c_str(), run.trial.c_str(),
                  KernelTypeName(row.kernel).c_str(), row.rms_error_deg, paper, row.training_lift_rms,
                  row.fit_time_s);
    }
  }
  std::printf("paper figures are for the walk; for the jog it reports the same trend (4.1.4)\n\n");
  for (const MotionRun& run : runs) {
    const RegressionEvalResult& r = run.result;
    std::printf("%s %s: %d frames at %.0f fps; %zu of %zu extremity DOFs move and are evaluated\n", run.label.c_str(),
                run.trial.c_str(), r.num_training_frames, r.fps, r.evaluated_columns.size(),
                r.extremity_columns.size());
    for (const auto& [name, m] : {std::pair<const char*, const GpdmModel*>{"full-body GPDM", &r.full},
                                  std::pair<const char*, const GpdmModel*>{"partial GPDM  ", &r.partial}}) {
      const GpdmTrainingSummary& t = m->training();
      std::printf("  %s D=%d, objective %.6g -> %.6g, %d iterations, %.2f s, smoothness %.4f\n", name,
                  m->DataDim(), t.initial_objective, t.objective, t.iterations, t.time_s, m->LatentSmoothness());
    }
    std::printf("  least-squares map X_part -> X_all: R^2 %.4f (through 0), %.4f (affine); at the initialisation %.4f\n",
                r.linear_map_r2, r.affine_map_r2, r.initial_linear_map_r2);
    std::printf("  exact training correspondence (floor) %.2f deg; mean x_all for every frame (no information) %.2f deg\n",
                r.training_correspondence_error_deg, r.mean_latent_error_deg);
    std::printf("  experiment %.1f s\n", r.time_s);
  }

  nlohmann::json doc;
  doc["format"] = "hgptrack-eval-regression";
  doc["version"] = 1;
  doc["hgptrack_version"] = hgpt::BuildVersion();
  doc["fps"] = a.fps;
  doc["iterations"] = o.full_gpdm.minimize.max_iterations;
  doc["balanced"] = a.balanced;
  doc["subtract_mean"] = a.subtract_mean;
  doc["start_frame"] = a.start_frame;
  doc["frames"] = a.frames;
  doc["seed"] = a.seed;
  doc["partial_init"] = a.init;
  doc["partial_init_noise"] = a.init_noise;
  doc["quick"] = a.quick;
  doc["rows"] = nlohmann::json::array();
  doc["motions"] = nlohmann::json::array();
  for (const MotionRun& run : runs) {
    const RegressionEvalResult& r = run.result;
    nlohmann::json kernels = nlohmann::json::array();
    for (const RegressionKernelResult& row : r.rows) {
      const nlohmann::json j = {{"motion", run.label},
                                {"trial", run.trial},
                                {"kernel", KernelTypeName(row.kernel)},
                                {"rms_error_deg", row.rms_error_deg},
                                {"paper_deg", run.label == "walk" ? PaperJson(row.paper_rms_error_deg) : nullptr},
                                {"training_lift_rms", row.training_lift_rms},
                                {"neg_log_likelihood", row.neg_log_likelihood},
                                {"log_params", std::vector<double>(row.log_params.data(),
                                                                   row.log_params.data() + row.log_params.size())},
                                {"fit_time_s", row.fit_time_s}};
      doc["rows"].push_back(j);
      kernels.push_back({{"kernel", KernelTypeName(row.kernel)}, {"predicted_full_latent", MatrixJson(row.predicted_full_latent)}});
    }
    doc["motions"].push_back({{"motion", run.label},
                              {"trial", run.trial},
                              {"training_frames", r.num_training_frames},
                              {"evaluated_dofs", r.evaluated_names},
                              {"extremity_dofs", r.extremity_columns.size()},
                              {"linear_map_r2", r.linear_map_r2},
                              {"affine_map_r2", r.affine_map_r2},
                              {"initial_linear_map_r2", r.initial_linear_map_r2},
                              {"floor_error_deg", r.training_correspondence_error_deg},
                              {"mean_latent_error_deg", r.mean_latent_error_deg},
                              {"time_s", r.time_s},
                              {"full_gpdm", GpdmJson(r.full)},
                              {"partial_gpdm", GpdmJson(r.partial)},
                              {"full_latent", MatrixJson(r.full.latent())},
                              {"partial_latent", MatrixJson(r.partial.latent())},
                              {"simulated_partial_latent", MatrixJson(r.simulated_partial_latent)},
                              {"kernels", kernels}});
  }
  WriteTextFile(a.json, doc.dump(1) + "\n");
  std::printf("\nwrote %s\n", a.json.c_str());

  if (!a.png.empty()) {
    std::vector<std::vector<LatentPanel>> rows;
    std::vector<std::string> labels;
    for (const MotionRun& run : runs) {
      rows.push_back(MotionPanels(run));
      char label[160];
      std::snprintf(label, sizeof(label), "%s %s (%d frames at %.0f fps): GPDM latent spaces and r: X_part -> X_all",
                    run.label.c_str(), run.trial.c_str(), run.result.num_training_frames, run.result.fps);
      labels.push_back(label);
    }
    WritePng(DrawLatentPanels(rows, labels, 300), a.png);
    std::printf("wrote %s\n", a.png.c_str());
  }
  return 0;
}

}  // namespace

void RegisterEvalRegressionCommand(CLI::App& eval, CommandRunner* run) {
  auto args = std::make_shared<EvalRegressionArgs>();
  CLI::App* cmd = eval.add_subcommand(
      "regression", "Regression experiment E1 (paper 4.1): lift extremity-angle latents to the full body "
                    "with linear, RBF and linear+RBF GP regression");
  AddDataOption(cmd, &args->data);
  cmd->add_option("--walk", args->walk, "CMU subject-35 walk trial")->capture_default_str();
  cmd->add_option("--jog", args->jog, "CMU subject-35 jog trial")->capture_default_str();
  cmd->add_flag("--no-jog", args->no_jog, "skip the jog");
  cmd->add_option("--fps", args->fps, "training frame rate (CMU is 120 fps; e.g. 30 or 60)")->capture_default_str();
  cmd->add_option("--iterations", args->iterations, "L-BFGS iterations of each GPDM")->capture_default_str();
  cmd->add_flag("--balanced", args->balanced, "balanced GPDMs (dynamics weighted by D/q; smoother latents)");
  cmd->add_flag("--subtract-mean", args->subtract_mean,
                "r subtracts the mean of X_all (the paper's GP is zero-mean; a linear kernel then has no offset)");
  cmd->add_option("--start-frame", args->start_frame, "training frame whose partial latent point starts the simulation")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "simulated frames (paper: 30)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of every random choice")->capture_default_str();
  cmd->add_option("--init", args->init,
                  "start of the partial latent space: pca (paper), pca_noise, rotation (random rotation of PCA), "
                  "random")
      ->check(CLI::IsMember({"pca", "pca_noise", "rotation", "random"}))
      ->capture_default_str();
  cmd->add_option("--init-noise", args->init_noise, "noise std of --init pca_noise / random (unit-std latent)")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "results file")->capture_default_str();
  cmd->add_option("--png", args->png, "latent-trajectory plot (empty: none)")->capture_default_str();
  cmd->add_flag("--quick", args->quick, "small settings (CI): 80 GPDM iterations, one regression restart");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar (as --log-level warning)");
  cmd->callback([run, args] { *run = [args] { return RunEvalRegression(*args); }; });
}

}  // namespace hgpt::app
