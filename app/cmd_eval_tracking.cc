// hgptrack eval tracking: the paper's tracking experiments E2-E4 (paper 4.2
// and 5.3) and beyond (held-out trial and subject, dropped points, noise),
// both trackers, printed beside the paper's figures and written as JSON.
#include <nlohmann/json.hpp>

#include <chrono>
#include <memory>
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/option_cli.h"
#include "pipeline/output_files.h"
#include "app/progress_bar.h"
#include "pipeline/trials.h"
#include "core/common/error.h"
#include "core/common/version.h"
#include "core/eval/tracking_eval.h"
#include "core/mocap/asf_amc.h"
#include "core/tracking/model_set_io.h"

namespace hgpt::app {

namespace {

struct EvalTrackingArgs {
  std::string data;  // empty: DefaultDataDir(), the repository's assets/
  std::string train = "35_01";
  std::string model;       // load instead of training
  std::string save_model;  // keep the trained set
  std::string json = "out/eval_tracking.json";
  bool quick = false;
  double grid_step = 10.0;
  double e2_theta = 90.0;
  int trials_e2 = 5;
  int trials_e3 = 10;
  int trials_e4 = 5;
  int frames = 60;
  TrackerOptions tracker;
  int threads = 0;
  bool quiet = false;
  std::shared_ptr<SettingsFlags> flags;
};

ModelSetOptions TrainOptions(const EvalTrackingArgs& a) {
  ModelSetOptions o;
  o.fps = 30.0;
  o.grid.theta_step_deg = a.grid_step;
  o.grid.phi_step_deg = a.grid_step;
  o.grid.phi_min_deg = -30.0;
  o.grid.phi_max_deg = 60.0;
  o.max_threads = a.threads;
  if (a.quick) {
    o.full_gpdm.minimize.max_iterations = 150;
    o.view_gpdm.minimize.max_iterations = 60;
    o.lift.num_restarts = 1;
    o.lift.minimize.max_iterations = 100;
  }
  return o;
}

void PrintRow(const TrackingRow& r) {
  std::printf("%-34s %-12s %7.2f ± %-6.2f %7.2f ± %-6.2f %7.1f %6d %8.1f   %s\n", r.scenario.c_str(),
              r.tracker.c_str(), r.angle_rms_deg.mean, r.angle_rms_deg.stddev, r.view_error_deg.mean,
              r.view_error_deg.stddev, 1000.0 * r.position_error_m.mean, r.num_particles, r.filter_fps,
              r.paper_reference.c_str());
  std::fflush(stdout);
}

nlohmann::json RowJson(const TrackingRow& r) {
  auto ms = [](const MeanSpread& s) { return nlohmann::json{{"mean", s.mean}, {"std", s.stddev}, {"n", s.count}}; };
  return {{"scenario", r.scenario},       {"tracker", r.tracker},
          {"paper", r.paper_reference},   {"angle_rms_deg", ms(r.angle_rms_deg)},
          {"view_error_deg", ms(r.view_error_deg)}, {"position_error_m", ms(r.position_error_m)},
          {"particles", r.num_particles}, {"frames", r.num_frames},
          {"filter_fps", r.filter_fps}};
}

int RunEvalTracking(EvalTrackingArgs a) {
  if (a.quick) {
    a.grid_step = std::max(a.grid_step, 30.0);
    a.trials_e2 = std::min(a.trials_e2, 2);
    a.trials_e3 = std::min(a.trials_e3, 2);
    a.trials_e4 = std::min(a.trials_e4, 2);
    a.frames = std::min(a.frames, 30);
  }
  const std::string asf35 = DataFile(a.data, "mocap/cmu/35.asf");
  const Skeleton sk35 = ReadAsf(asf35);
  const std::vector<TrainingTrial> train = LoadTrials(asf35, {DataFile(a.data, "mocap/cmu/" + a.train + ".amc")});
  ProgressBar bar(a.quiet);

  HierarchicalModelSet models;
  ModelSetOptions mo = TrainOptions(a);
  if (!a.model.empty()) {
    models = LoadModelSet(a.model);
  } else {
    models = TrainModelSet(train, mo, bar.Callback());
    if (!a.save_model.empty()) SaveModelSet(models, a.save_model);
  }
  // E2 uses one virtual view (paper 4.2): a set with a single view model.
  ModelSetOptions one = mo;
  one.grid.theta_step_deg = 360.0;
  one.grid.theta_offset_deg = a.e2_theta;
  one.grid.phi_min_deg = one.grid.phi_max_deg = 0.0;
  const HierarchicalModelSet e2_models = TrainModelSet(train, one, bar.Callback());
  bar.Finish();

  const Motion train_motion = Subsample(train.front().motion, models.fps);
  const Motion held_trial = Subsample(ReadAmc(DataFile(a.data, "mocap/cmu/35_02.amc"), sk35), models.fps);
  const Skeleton sk07 = ReadAsf(DataFile(a.data, "mocap/cmu/07.asf"));
  const Motion held_subject = Subsample(ReadAmc(DataFile(a.data, "mocap/cmu/07_01.amc"), sk07), models.fps);
  const int frames = std::min({a.frames, train_motion.NumFrames(), held_trial.NumFrames(), held_subject.NumFrames()});

  std::vector<TrackingRow> rows;
  std::printf("\n%-34s %-12s %16s %16s %7s %6s %8s   %s\n", "scenario", "tracker", "angle RMS [deg]",
              "view err [deg]", "pos[mm]", "N", "fps", "paper");
  auto run = [&](const HierarchicalModelSet& m, TrackingScenario s, std::vector<TrackerKind> kinds) {
    for (const TrackingRow& r : RunTrackingScenario(m, s, kinds, bar.Callback())) {
      bar.Finish();
      PrintRow(r);
      rows.push_back(r);
    }
  };
  TrackingTableInputs in;
  in.models = &models;
  in.e2_models = &e2_models;
  in.train_motion = &train_motion;
  in.train_name = a.train;
  in.held_trial = &held_trial;
  in.held_subject = &held_subject;
  in.frames = frames;
  in.e2_theta_deg = a.e2_theta;
  in.trials_e2 = a.trials_e2;
  in.trials_e3 = a.trials_e3;
  in.trials_other = a.trials_e4;
  in.tracker = a.tracker;
  in.tracker.max_threads = a.threads;
  for (const TrackingTableEntry& e : PaperTrackingTable(in))
    run(*e.models, e.scenario, {TrackerKind::kBaseline, TrackerKind::kHierarchical});

  nlohmann::json doc;
  doc["format"] = "hgptrack-eval-tracking";
  doc["version"] = 1;
  doc["hgptrack_version"] = hgpt::BuildVersion();
  // The build that trained the model set: this one, or the one that wrote --model.
  doc["model_hgptrack_version"] = a.model.empty() ? hgpt::BuildVersion() : models.hgptrack_version;
  doc["train"] = a.train;
  doc["fps"] = models.fps;
  doc["grid_step_deg"] = models.grid_options.theta_step_deg;
  doc["views"] = models.views.size();
  doc["quick"] = a.quick;
  doc["rows"] = nlohmann::json::array();
  for (const TrackingRow& r : rows) doc["rows"].push_back(RowJson(r));
  WriteTextFile(a.json, doc.dump(1) + "\n");
  std::printf("\nwrote %s\n", a.json.c_str());
  return 0;
}

}  // namespace

void RegisterEvalTrackingCommand(CLI::App& eval, CommandRunner* run) {
  auto args = std::make_shared<EvalTrackingArgs>();
  CLI::App* cmd = eval.add_subcommand("tracking", "Tracking experiments E2-E4 and beyond, both trackers");
  cmd->add_option("--data", args->data, "folder holding mocap/cmu/ (default: the repository's assets/)");
  cmd->add_option("--train", args->train, "CMU subject-35 trial to train on")->capture_default_str();
  cmd->add_option("--model", args->model, "load this model set instead of training")->check(CLI::ExistingFile);
  cmd->add_option("--save-model", args->save_model, "save the trained model set here");
  cmd->add_option("--json", args->json, "results file")->capture_default_str();
  cmd->add_option("--grid-step", args->grid_step, "view-sphere spacing (degrees) of the trained set")
      ->capture_default_str();
  cmd->add_option("--e2-view", args->e2_theta, "azimuth of E2's single virtual view")->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames per test clip")->capture_default_str();
  cmd->add_option("--trials-e2", args->trials_e2, "trials of E2 (paper: 5)")->capture_default_str();
  cmd->add_option("--trials-e3", args->trials_e3, "trials of E3 (paper: 10)")->capture_default_str();
  cmd->add_option("--trials", args->trials_e4, "trials of E4 and the other rows (paper: 5)")->capture_default_str();
  cmd->add_flag("--quick", args->quick, "small settings (CI): coarse grid, few trials and frames");
  // The view prior is each scenario's own.
  args->flags = std::make_shared<SettingsFlags>(cmd, AppSettings{}, std::vector<std::string>{"tracker"});
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar (as --log-level warning)");
  cmd->callback([run, args] {
    args->tracker = ResolveSettings(AppSettings{}, "", args->flags->Explicit()).tracker;
    args->threads = args->tracker.max_threads;
    *run = [args] { return RunEvalTracking(*args); };
  });
}

}  // namespace hgpt::app
