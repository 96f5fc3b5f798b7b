// core/common/atomic_file.h: a write either replaces the file completely or
// leaves it as it was (absent, or its old bytes), and no temporary stays
// behind after a failure: a missing folder, a writer that throws, and a
// write the kernel refuses (RLIMIT_FSIZE, in a child process).
#include "core/common/atomic_file.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/common/error.h"
#include "tests/test_data.h"

namespace hgpt {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every entry of a folder (to see that no temporary is left).
int Entries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

TEST(AtomicFile, WritesAndReplacesWholeFiles) {
  const fs::path dir = testing::TempDir("write");
  const std::string path = (dir / "out.bin").string();
  WriteFileAtomically(path, std::string("first\0bytes", 11));
  EXPECT_EQ(Slurp(path), std::string("first\0bytes", 11));
  WriteFileAtomically(path, "second");
  EXPECT_EQ(Slurp(path), "second");
  EXPECT_EQ(Entries(dir), 1);
  EXPECT_NE(AtomicTempPath(path).find(path + ".tmp."), std::string::npos);
  // A bare file name works too (the folder is ".").
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  WriteFileAtomically("bare.txt", "x");
  fs::current_path(cwd);
  EXPECT_EQ(Slurp(dir / "bare.txt"), "x");
}

TEST(AtomicFile, MissingFolderNamesThePathAndLeavesNothing) {
  const fs::path dir = testing::TempDir("missing");
  const std::string path = (dir / "no_such_folder" / "out.bin").string();
  try {
    WriteFileAtomically(path, "bytes");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(Entries(dir), 0);
}

TEST(AtomicFile, AWriterThatThrowsLeavesTheOldFile) {
  const fs::path dir = testing::TempDir("throws");
  const std::string path = (dir / "model.hgpm").string();
  for (const bool existed : {false, true}) {
    SCOPED_TRACE(existed ? "old file present" : "no old file");
    if (existed) WriteFileAtomically(path, "old content");
    try {
      AtomicFileWriter out(path);
      out.Write("half of a new ");
      EXPECT_TRUE(fs::exists(out.temp_path()));
      throw std::runtime_error("writer failed");
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "writer failed");
    }
    if (existed) {
      EXPECT_EQ(Slurp(path), "old content");
    } else {
      EXPECT_FALSE(fs::exists(path));
    }
    EXPECT_EQ(Entries(dir), existed ? 1 : 0);
  }
}

// In the death-test child: caps the file size at 4 KiB and writes 100 kB;
// exits 0 when the write failed with an InputError naming the file and the
// kernel's reason.
[[noreturn]] void WriteUnderFileSizeLimit(const std::string& path) {
  signal(SIGXFSZ, SIG_IGN);
  rlimit limit{};
  limit.rlim_cur = limit.rlim_max = 4096;
  if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(3);
  try {
    WriteFileAtomically(path, std::string(100000, 'x'));
  } catch (const InputError& e) {
    const std::string what = e.what();
    _exit(what.find(path) == 0 && what.find("File too large") != std::string::npos ? 0 : 2);
  }
  _exit(1);
}

// The kernel refuses the write past RLIMIT_FSIZE (EFBIG), as it would on a
// full disk (ENOSPC): the error names the file, the old file is untouched,
// the temporary is gone. In a child process, since the limit is process-wide.
TEST(AtomicFile, AWriteTheSystemRefusesLeavesTheOldFile) {
  const fs::path dir = testing::TempDir("efbig");
  const std::string path = (dir / "settings.json").string();
  WriteFileAtomically(path, "old content");
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(WriteUnderFileSizeLimit(path), ::testing::ExitedWithCode(0), "");
  EXPECT_EQ(Slurp(path), "old content");
  EXPECT_EQ(Entries(dir), 1);
}

}  // namespace
}  // namespace hgpt
