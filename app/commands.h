#pragma once
// Each subcommand registers itself on the CLI11 app and returns the function
// that runs it after parsing. main() owns error handling and exit codes.

#include <CLI/CLI.hpp>

#include <functional>

namespace hgpt::pipeline {}

namespace hgpt::app {

// app/ is the command line over the pipeline library (docs/architecture.md):
// its names are used here unqualified.
using namespace hgpt::pipeline;

using CommandRunner = std::function<int()>;

// Adds a subcommand and binds its options; *run is set to its runner.
using CommandRegistrar = void (*)(CLI::App& app, CommandRunner* run);

// `mocap info` and `mocap convert` (app/cmd_mocap.cc).
void RegisterMocapCommands(CLI::App& app, CommandRunner* run);
// `train` (app/cmd_train.cc).
void RegisterTrainCommand(CLI::App& app, CommandRunner* run);
// `model info` (app/cmd_model.cc).
void RegisterModelCommands(CLI::App& app, CommandRunner* run);
// `track` (app/cmd_track.cc).
void RegisterTrackCommand(CLI::App& app, CommandRunner* run);
// `eval tracking` under the `eval` command (app/cmd_eval_tracking.cc).
void RegisterEvalTrackingCommand(CLI::App& eval, CommandRunner* run);
// `eval regression` under the `eval` command: experiment E1, paper 4.1
// (app/cmd_eval_regression.cc).
void RegisterEvalRegressionCommand(CLI::App& eval, CommandRunner* run);
// `eval motions`: several motions of one set (app/cmd_eval_tracking.cc).
void RegisterEvalMotionsCommand(CLI::App& eval, CommandRunner* run);
// `eval video` under the `eval` command: a video scored against hand marks
// (app/cmd_eval_video.cc).
void RegisterEvalVideoCommand(CLI::App& eval, CommandRunner* run);
// `demo` (app/cmd_demo.cc).
void RegisterDemoCommand(CLI::App& app, CommandRunner* run);

// hgptrack recover PREFIX (app/cmd_recover.cc).
void RegisterRecoverCommand(CLI::App& app, CommandRunner* run);

// `gui`: the pipeline in a GLFW + Dear ImGui window (app/cmd_gui.cc; only
// when built with HGPT_WITH_GUI).
void RegisterGuiCommand(CLI::App& app, CommandRunner* run);

// `render-mocap`: a trial rendered off-screen with ground truth (app/cmd_render.cc).
void RegisterRenderCommands(CLI::App& app, CommandRunner* run);


}  // namespace hgpt::app
