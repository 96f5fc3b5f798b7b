// hgptrack eval tracking: the paper's tracking experiments E2-E4 (paper 4.2
// and 5.3) and beyond (held-out trial and subject, dropped points, noise),
// both trackers, printed beside the paper's figures and written as JSON.
#include <nlohmann/json.hpp>

#include <algorithm>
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
#include "core/mocap/concatenate.h"
#include "core/tracking/model_set_io.h"

namespace hgpt::app {

namespace {

// The paper's experiments track with N = 100 (paper 4.2 and 5.3); the
// product's default N is larger (core/tracking/tracker.h).
AppSettings PaperProtocolSettings() {
  AppSettings s;
  s.tracker.num_particles = 100;
  return s;
}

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

void PrintHeader() {
  std::printf("\n%-40s %-12s %16s %16s %14s %7s %7s %7s %7s %6s %8s   %s\n", "scenario", "tracker",
              "angle RMS [deg]", "view err [deg]", "MPJPE", "PA", "mirror", "floor", "label%", "N", "fps", "paper");
  std::printf("%-40s %-12s %16s %16s %14s %7s %7s %7s %7s\n", "", "", "", "", "[mm] ± s.e.", "[mm]", "[mm]", "[mm]",
              "settled");
}

void PrintRow(const TrackingRow& r) {
  char angle[64] = "             n/a";  // another subject's skeleton: angles do not compare
  if (r.angles_comparable) std::snprintf(angle, sizeof angle, "%7.2f ± %-6.2f", r.angle_rms_deg.mean, r.angle_rms_deg.stddev);
  char label[16] = "      -";
  if (r.labels_scored) std::snprintf(label, sizeof label, "%7.1f", 100.0 * r.settled_label_accuracy.mean);
  // The MPJPE's standard error over the row's trials (docs/design.md 5).
  const double mpjpe_se = r.position_error_m.StandardError();
  std::printf("%-40s %-12s %s %7.2f ± %-6.2f %7.1f ± %-4.1f %7.1f %7.1f %7.1f %s %6d %8.1f   %s\n",
              r.scenario.c_str(), r.tracker.c_str(), angle, r.view_error_deg.mean, r.view_error_deg.stddev,
              1000.0 * r.position_error_m.mean, 1000.0 * mpjpe_se, 1000.0 * r.pa_position_error_m.mean,
              1000.0 * r.mirror_position_error_m.mean, 1000.0 * r.pose_floor_m, label, r.num_particles, r.filter_fps,
              r.paper_reference.c_str());
  std::fflush(stdout);
}

// docs/formats.md: Evaluation results.
nlohmann::json RowJson(const TrackingRow& r) {
  auto ms = [](const MeanSpread& s) { return nlohmann::json{{"mean", s.mean}, {"std", s.stddev}, {"n", s.count}}; };
  auto mm = [](const MeanSpread& s) {
    return nlohmann::json{
        {"mean", 1000.0 * s.mean}, {"std", 1000.0 * s.stddev}, {"se", 1000.0 * s.StandardError()}, {"n", s.count}};
  };
  nlohmann::json j = {{"scenario", r.scenario},
                      {"tracker", r.tracker},
                      {"paper", r.paper_reference},
                      {"angle_rms_deg", r.angles_comparable ? ms(r.angle_rms_deg) : nlohmann::json()},
                      {"view_error_deg", ms(r.view_error_deg)},
                      {"position_error_m", ms(r.position_error_m)},
                      {"mpjpe_mm", mm(r.position_error_m)},
                      {"pa_mpjpe_mm", mm(r.pa_position_error_m)},
                      {"mirror_mpjpe_mm", mm(r.mirror_position_error_m)},
                      {"pose_floor_mm", 1000.0 * r.pose_floor_m},
                      {"particles", r.num_particles},
                      {"frames", r.num_frames},
                      {"filter_fps", r.filter_fps}};
  if (r.labels_scored) {
    j["label_accuracy"] = ms(r.label_accuracy);
    j["settled_label_accuracy"] = ms(r.settled_label_accuracy);
    j["frames_to_switch"] = ms(r.frames_to_switch);
  }
  return j;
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
  PrintHeader();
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

struct EvalMotionsArgs {
  std::string data;  // empty: DefaultDataDir()
  std::string model;
  std::string json = "out/eval_motions.json";
  std::string walk_label = "walk";
  std::string jog_label = "jog";
  std::string walk;  // held-out walk trial; empty: the first subject-35 walk the set was not trained on
  std::string jog;   // held-out jog trial; empty: likewise among the jogs
  std::string subject = "07_01";
  int frames = 60;
  // Five trials left a standard error of about 6 mm on the jog rows, as
  // large as the gaps the rows are read for (docs/design.md: Several motions).
  int trials = 20;
  int blend = 6;
  bool quick = false;
  TrackerOptions tracker;
  bool quiet = false;
  std::shared_ptr<SettingsFlags> flags;
};

// Every trial any motion of the set was trained on.
std::vector<std::string> TrainedTrials(const HierarchicalModelSet& models) {
  std::vector<std::string> used;
  for (int m = 0; m < models.NumMotions(); ++m)
    for (const std::string& t : models.MotionModels(m).trial_names) used.push_back(t);
  return used;
}

// The first of `candidates` (CMU trial names) that is in the data folder and
// that no motion of the set was trained on.
std::string HeldOut(const HierarchicalModelSet& models, const std::string& data, const std::vector<std::string>& candidates,
                    const std::string& what) {
  const std::vector<std::string> used = TrainedTrials(models);
  for (const std::string& c : candidates) {
    if (std::find(used.begin(), used.end(), c) != used.end()) continue;
    try {
      DataFile(data, "mocap/cmu/" + c + ".amc");
      return c;
    } catch (const InputError&) {
    }
  }
  throw InputError(data.empty() ? DefaultDataDir() : data,
                   "no " + what + " trial of subject 35 that the model set was not trained on (give --" + what + ")");
}

int RunEvalMotions(EvalMotionsArgs a) {
  if (a.quick) {
    a.trials = std::min(a.trials, 2);
    a.frames = std::min(a.frames, 30);
  }
  HierarchicalModelSet models = LoadModelSet(a.model);
  const int walk_m = models.FindMotion(a.walk_label);
  const int jog_m = models.FindMotion(a.jog_label);
  std::string labels;
  for (const std::string& l : models.MotionLabels()) labels += (labels.empty() ? "" : ", ") + l;
  if (walk_m < 0 || jog_m < 0)
    throw InputError(a.model, "eval motions needs motions labelled '" + a.walk_label + "' and '" + a.jog_label +
                                  "' (the set has " + labels + "; see --walk-label, --jog-label)");
  std::vector<std::string> walks, jogs;
  for (int t = 1; t <= 16; ++t) walks.push_back((t < 10 ? "35_0" : "35_") + std::to_string(t));
  for (int t = 17; t <= 26; ++t) jogs.push_back("35_" + std::to_string(t));
  if (a.walk.empty()) a.walk = HeldOut(models, a.data, walks, "walk");
  if (a.jog.empty()) a.jog = HeldOut(models, a.data, jogs, "jog");
  const Skeleton sk35 = ReadAsf(DataFile(a.data, "mocap/cmu/35.asf"));
  const Motion walk = Subsample(ReadAmc(DataFile(a.data, "mocap/cmu/" + a.walk + ".amc"), sk35), models.fps);
  const Motion jog = Subsample(ReadAmc(DataFile(a.data, "mocap/cmu/" + a.jog + ".amc"), sk35), models.fps);
  const std::string subject_id = a.subject.substr(0, a.subject.find('_'));
  // The subject's rows say whether the set saw other trials of that subject
  // (docs/design.md: Subjects); a set trained on the trial itself is refused.
  std::vector<std::string> subject_trained;
  for (const std::string& t : TrainedTrials(models)) {
    if (t == a.subject)
      throw InputError(a.model, "the model set was trained on " + a.subject + "; give another --subject");
    if (t.rfind(subject_id + "_", 0) == 0) subject_trained.push_back(t);
  }
  const std::string subject_row = subject_trained.empty() ? "held-out subject " + a.subject
                                                          : "seen subject " + a.subject;
  const Skeleton sk_subject = ReadAsf(DataFile(a.data, "mocap/cmu/" + subject_id + ".asf"));
  const Motion subject = Subsample(ReadAmc(DataFile(a.data, "mocap/cmu/" + a.subject + ".amc"), sk_subject), models.fps);
  // Walk -> jog -> walk: the held-out walk cut in two around the jog.
  const int half = std::min(40, walk.NumFrames() / 2);
  Motion walk_a = walk, walk_b = walk;
  walk_a.frames = walk.frames.topRows(half).eval();
  walk_b.frames = walk.frames.middleRows(half, std::min(half, walk.NumFrames() - half)).eval();
  const ConcatenatedMotion mixed = ConcatenateMotions({walk_a, jog, walk_b}, a.blend);
  std::vector<int> mixed_truth;
  for (int p : mixed.part_of_frame) mixed_truth.push_back(p == 1 ? jog_m : walk_m);

  ProgressBar bar(a.quiet);
  std::vector<TrackingRow> rows;
  PrintHeader();
  TrackingScenario e3;
  e3.paper_reference = "-";
  e3.observations.view = {180.0, 0.0};
  e3.tracker = a.tracker;
  e3.tracker.initial_view = e3.observations.view;
  e3.trials = a.trials;
  TrackingScenario e4 = e3;
  SetE4Scene(&e4);
  const auto add = [&](TrackingScenario s, const std::string& name, const Motion& motion, int label,
                       const std::vector<int>& truth = {}) {
    s.name = name;
    s.test_motion = &motion;
    s.num_frames = truth.empty() ? std::min(a.frames, motion.NumFrames()) : motion.NumFrames();
    s.true_motion = truth.empty() ? std::vector<int>(motion.NumFrames(), label) : truth;
    for (const TrackingRow& r :
         RunTrackingScenario(models, s, {TrackerKind::kBaseline, TrackerKind::kHierarchical}, bar.Callback())) {
      bar.Finish();
      PrintRow(r);
      rows.push_back(r);
    }
  };
  add(e3, "E3 held-out walk " + a.walk, walk, walk_m);
  add(e3, "E3 held-out jog " + a.jog, jog, jog_m);
  add(e4, "E4 held-out jog " + a.jog, jog, jog_m);
  add(e3, "E3 " + subject_row, subject, walk_m);
  // The same tracked and scored on the subject's own bone lengths (the
  // model's angles and axes): what `track --skeleton` gives a user who
  // passes their ASF (docs/design.md: Errors that compare across subjects).
  // The set carries them for this row only: a copy of it would double the
  // memory of a set of hundreds of MB to change its bone lengths.
  const Skeleton model_skeleton = models.skeleton;
  UseBoneLengthsOf(sk_subject, subject_id + ".asf", &models);
  add(e3, "E3 " + subject_row + ", its bones", subject, walk_m);
  models.skeleton = model_skeleton;
  for (HierarchicalModelSet& m : models.other_motions) m.skeleton = model_skeleton;
  TrackingScenario side = e3;
  side.observations.view = {90.0, 10.0};
  side.tracker.initial_view = side.observations.view;
  // The held-out subject from the side and by E4's static camera too: the
  // back view (E3) hides which leg is forward (docs/design.md: E2-E4).
  add(side, subject_row + " theta=90", subject, walk_m);
  add(e4, "E4 " + subject_row, subject, walk_m);
  add(side, "walk-jog-walk (" + a.walk + ", " + a.jog + ") theta=90", mixed.motion, -1, mixed_truth);
  add(e4, "E4 walk-jog-walk (" + a.walk + ", " + a.jog + ")", mixed.motion, -1, mixed_truth);

  nlohmann::json doc;
  doc["format"] = "hgptrack-eval-motions";
  doc["version"] = 1;
  doc["hgptrack_version"] = hgpt::BuildVersion();
  doc["model_hgptrack_version"] = models.hgptrack_version;
  doc["model"] = a.model;
  doc["motions"] = models.MotionLabels();
  nlohmann::json trained = nlohmann::json::object();
  for (int m = 0; m < models.NumMotions(); ++m) trained[models.MotionModels(m).motion_label] = models.MotionModels(m).trial_names;
  doc["trained_on"] = trained;
  doc["held_out"] = {{"walk", a.walk}, {"jog", a.jog}, {"subject", a.subject}};
  // Other trials of the subject the set was trained on (empty: a held-out subject).
  doc["subject_trials_trained"] = subject_trained;
  doc["settle_frames"] = e3.settle_frames;
  doc["blend_frames"] = a.blend;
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
  AddDataOption(cmd, &args->data);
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
  args->flags = std::make_shared<SettingsFlags>(cmd, PaperProtocolSettings(), std::vector<std::string>{"tracker"});
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar (as --log-level warning)");
  cmd->callback([run, args] {
    args->tracker = ResolveSettings(PaperProtocolSettings(), "", args->flags->Explicit()).tracker;
    args->threads = args->tracker.max_threads;
    *run = [args] { return RunEvalTracking(*args); };
  });
}

void RegisterEvalMotionsCommand(CLI::App& eval, CommandRunner* run) {
  auto args = std::make_shared<EvalMotionsArgs>();
  CLI::App* cmd = eval.add_subcommand(
      "motions", "Several motions: held-out walk and jog, another subject, walk-jog-walk with the motion label; "
                 "both trackers, errors in mm");
  cmd->add_option("--model", args->model, "model set with a walk and a jog motion (train --motion)")
      ->required()
      ->check(CLI::ExistingFile);
  AddDataOption(cmd, &args->data);
  cmd->add_option("--json", args->json, "results file")->capture_default_str();
  cmd->add_option("--walk-label", args->walk_label, "label of the walk motion in the set")->capture_default_str();
  cmd->add_option("--jog-label", args->jog_label, "label of the jog motion in the set")->capture_default_str();
  cmd->add_option("--walk", args->walk, "held-out walk trial (default: the first 35_xx walk the set did not train on)");
  cmd->add_option("--jog", args->jog, "held-out jog trial (default: the first 35_xx jog the set did not train on)");
  cmd->add_option("--subject", args->subject, "a walk of another subject (CMU SS_TT)")->capture_default_str();
  cmd->add_option("--frames", args->frames, "frames per single-motion test clip")->capture_default_str();
  cmd->add_option("--trials", args->trials, "trials per row")->capture_default_str();
  cmd->add_option("--blend", args->blend, "frames of blend between the walk-jog-walk parts")->capture_default_str();
  cmd->add_flag("--quick", args->quick, "small settings (CI): few trials and frames");
  args->flags = std::make_shared<SettingsFlags>(cmd, AppSettings{}, std::vector<std::string>{"tracker"});
  cmd->add_flag("-q,--quiet", args->quiet, "no progress bar (as --log-level warning)");
  cmd->callback([run, args] {
    args->tracker = ResolveSettings(AppSettings{}, "", args->flags->Explicit()).tracker;
    *run = [args] { return RunEvalMotions(*args); };
  });
}

}  // namespace hgpt::app
