// hgptrack: recover full-body 3-D motion from partial observations (head,
// hand tips, foot tips, pelvis) with hierarchical GPDMs.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <exception>
#include <new>

#include "app/commands.h"
#include "app/log.h"
#include "core/common/error.h"
#include "core/common/version.h"

int main(int argc, char** argv) {
  CLI::App app{
      "HGPTrack: full-body 3-D motion from the head, hand tips, foot tips and pelvis,\n"
      "with hierarchical Gaussian process dynamical models (Matsumoto, Wu, Matsuura)."};
  app.require_subcommand(1);
  // The version of this build (git describe at build time; core/common/version.h).
  app.set_version_flag("--version", "hgptrack " + hgpt::BuildVersion());

  std::string log_level = "info";
  app.add_option("--log-level", log_level,
                 "what goes to stderr besides errors: info (progress and notes), warning, error")
      ->check(CLI::IsMember({"error", "warning", "info"}))
      ->capture_default_str();
  // The option may follow the subcommand too: `hgptrack track ... --log-level warning`.
  app.fallthrough();

  hgpt::app::CommandRunner run;
  hgpt::app::RegisterMocapCommands(app, &run);
  hgpt::app::RegisterTrainCommand(app, &run);
  hgpt::app::RegisterModelCommands(app, &run);
  hgpt::app::RegisterTrackCommand(app, &run);
  CLI::App* eval = app.add_subcommand("eval", "The paper's experiments, printed beside its figures and written as JSON");
  eval->require_subcommand(1);
  hgpt::app::RegisterEvalTrackingCommand(*eval, &run);
  hgpt::app::RegisterEvalRegressionCommand(*eval, &run);
  hgpt::app::RegisterEvalMotionsCommand(*eval, &run);
  hgpt::app::RegisterEvalVideoCommand(*eval, &run);
  hgpt::app::RegisterDemoCommand(app, &run);
  hgpt::app::RegisterRecoverCommand(app, &run);
  hgpt::app::RegisterRenderCommands(app, &run);
#ifdef HGPT_WITH_GUI
  hgpt::app::RegisterGuiCommand(app, &run);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  hgpt::app::SetLogLevel(hgpt::app::ParseLogLevel(log_level));
  try {
    return run ? run() : 2;
  } catch (const hgpt::InputError& e) {
    std::fprintf(stderr, "hgptrack: error: %s\n", e.what());
  } catch (const hgpt::OptionsError& e) {
    std::fprintf(stderr, "hgptrack: invalid option: %s\n", e.what());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "hgptrack: error: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hgptrack: error: %s\n", e.what());
  }
  return 1;
}
