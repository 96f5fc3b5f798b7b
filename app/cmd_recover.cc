// hgptrack recover PREFIX: finishes the track files of a run that died
// (pipeline/recover.h; docs/formats.md: Track output JSON Lines,
// "Streaming and crashes").
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "pipeline/recover.h"

namespace hgpt::app {

void RegisterRecoverCommand(CLI::App& app, CommandRunner* run) {
  auto prefix = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "recover",
      "Finish the outputs of a `track` or `demo` run that was killed: cut PREFIX.{jsonl,csv,bvh} to the frames "
      "all of them hold complete, set the BVH frame count, write PREFIX.json");
  cmd->add_option("prefix", *prefix, "the run's output prefix (its -o)")->required();
  cmd->callback([run, prefix] {
    *run = [prefix] {
      const RecoverReport r = RecoverTrackFiles(TrackFilePaths::WithPrefix(*prefix));
      const auto count = [](int64_t n) { return n < 0 ? std::string("no file") : std::to_string(n); };
      std::printf("complete frames: jsonl %s, csv %s, bvh %s\n", count(r.jsonl_frames).c_str(),
                  count(r.csv_frames).c_str(), count(r.bvh_frames).c_str());
      std::printf("recovered %lld frames ->", static_cast<long long>(r.frames));
      for (const std::string& f : r.written) std::printf(" %s", f.c_str());
      std::printf("\n");
      return 0;
    };
  });
}

}  // namespace hgpt::app
