// `hgptrack train` killed (SIGKILL) at many moments of its saves leaves at
// --output either the file that was there before, or a complete model set
// (a checkpoint or the final one), or no file: never a damaged one
// (docs/formats.md: Writing files). Runs the built hgptrack on the CMU walk
// in assets/ at 30 frames/s with a tiny grid, so each run takes seconds.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/common/error.h"
#include "core/tracking/model_set_io.h"
#include "tests/test_data.h"

extern char** environ;

namespace hgpt::pipeline {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

pid_t SpawnTrain(const std::string& output, const fs::path& log) {
  const std::string cmu = std::string(HGPT_SOURCE_DIR) + "/assets/mocap/cmu/";
  std::vector<std::string> all{HGPTRACK_EXE,       "train",  "--asf",   cmu + "35.asf", "--amc",
                               cmu + "35_01.amc", "-o",     output,    "--fps",        "30",
                               "--grid-step",     "90",     "--phi-min", "0",          "--phi-max",
                               "0",               "--full-iterations", "5", "--view-iterations", "3",
                               "--threads",       "1",      "-q"};
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, HGPTRACK_EXE, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error(std::string("cannot start ") + HGPTRACK_EXE);
  return pid;
}

// The temporaries of the atomic writer ("<output>.tmp.<pid>") in `dir`.
int CountTemporaries(const fs::path& dir, const std::string& output_name) {
  int n = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().rfind(output_name + ".tmp.", 0) == 0) ++n;
  }
  return n;
}

// The model set at `path` loads (throws the loader's InputError otherwise).
void ExpectLoads(const fs::path& path, const std::string& context) {
  try {
    const HierarchicalModelSet set = LoadModelSet(path.string());
    EXPECT_EQ(set.NumFrames(), 90) << context;  // 35_01 at 30 frames/s
  } catch (const InputError& e) {
    ADD_FAILURE() << context << ": damaged file under the final name: " << e.what();
  }
}

TEST(TrainCommand, KilledDuringItsSavesLeavesTheOldFileOrAWholeOneNeverADamagedOne) {
  const fs::path dir = testing::TempDir("kill");
  const fs::path output = dir / "walk.hgpm";
  // One complete run: the reference, and the "old file" of the runs below.
  {
    const pid_t pid = SpawnTrain(output.string(), dir / "log.txt");
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << Slurp(dir / "log.txt");
    ExpectLoads(output, "complete run");
    EXPECT_EQ(CountTemporaries(dir, "walk.hgpm"), 0);
  }
  const std::string old_bytes = Slurp(output);
  fs::copy_file(output, dir / "old.hgpm");

  // Each run is killed a little later after a temporary appears, from
  // at once to well after the rename, at the checkpoint save or the final
  // one; half the runs start with the old file in place.
  constexpr int kRuns = 12;
  int killed_mid_save = 0;  // kills that left a temporary: they landed inside a save
  int old_kept = 0, replaced = 0, absent = 0;
  for (int run = 0; run < kRuns; ++run) {
    const bool with_old = run % 2 == 1;
    const int save = (run / 2) % 2;                // which appearance of a temporary: checkpoint, final
    const auto delay = std::chrono::microseconds(500 * (run / 4));  // 0 .. 1 ms
    const std::string context = "run " + std::to_string(run) + (with_old ? " (old file present)" : " (no old file)") +
                                ", save " + std::to_string(save) + ", delay " + std::to_string(delay.count()) + " us";
    SCOPED_TRACE(context);
    fs::remove(output);
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().filename().string().rfind("walk.hgpm.tmp.", 0) == 0) fs::remove(e.path());
    }
    if (with_old) fs::copy_file(dir / "old.hgpm", output);

    const pid_t pid = SpawnTrain(output.string(), dir / "log.txt");
    // Busy polling of the one name the child's writer uses (the saves last
    // a few milliseconds): count its appearances.
    const std::string temp = output.string() + ".tmp." + std::to_string(pid);
    int appearances = 0;
    bool present = false, exited = false;
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      const bool now_present = access(temp.c_str(), F_OK) == 0;
      if (now_present && !present && appearances++ == save) break;
      present = now_present;
    }
    if (!exited) {
      std::this_thread::sleep_for(delay);
      kill(pid, SIGKILL);
      ASSERT_EQ(waitpid(pid, &status, 0), pid);
    }
    if (CountTemporaries(dir, "walk.hgpm") > 0) ++killed_mid_save;
    if (!fs::exists(output)) {
      EXPECT_FALSE(with_old) << "the old file disappeared";
      ++absent;
    } else if (with_old && Slurp(output) == old_bytes) {
      ++old_kept;
    } else {
      ExpectLoads(output, context);
      ++replaced;
    }
  }
  std::printf("[          ] %d runs: %d killed inside a save, old file kept %d, replaced by a whole set %d, absent %d\n",
              kRuns, killed_mid_save, old_kept, replaced, absent);
  // The kills must have landed inside saves, or the test proves nothing.
  EXPECT_GE(killed_mid_save, kRuns / 4);
}

}  // namespace
}  // namespace hgpt::pipeline
