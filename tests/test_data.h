#pragma once
// Access to the tests' data: ../shared/data, else the project's assets/.
// A test that needs a file neither holds is skipped, saying why
// (HGPT_REQUIRE_DATA); a missing file it did not declare fails it loudly.

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace hgpt::testing {

// Where a data file is: the shared development set (HGPT_DATA_DIR, the
// project's ../shared/data), else the project's assets/ (the few CMU files a
// clone ships, byte for byte the same ones: assets/mocap/cmu/SHA256SUMS and
// the assets/sha256 test). Empty when neither holds it.
inline std::string FindDataFile(const std::string& relative) {
  for (const std::filesystem::path& dir :
       {std::filesystem::path(HGPT_DATA_DIR), std::filesystem::path(HGPT_SOURCE_DIR) / "assets"}) {
    const std::filesystem::path p = dir / relative;
    if (std::filesystem::exists(p)) return p.string();
  }
  return "";
}

// Why a test that reads `relative` cannot run here, or "" when it can.
inline std::string MissingData(const std::string& relative) {
  if (!FindDataFile(relative).empty()) return "";
  return "needs " + relative + ", which is neither in " + std::string(HGPT_DATA_DIR) +
         " (../shared/data, the development set CI has) nor in the project's assets/";
}

// Absolute path of a data file (FindDataFile); throws, failing the test with
// the message, when it is in neither place. A test that reads a file outside
// assets/ starts with HGPT_REQUIRE_DATA for it, so that on a machine without
// ../shared it is skipped, saying why, instead of failing.
inline std::string DataPath(const std::string& relative) {
  const std::string p = FindDataFile(relative);
  if (p.empty()) throw std::runtime_error("test data missing: " + MissingData(relative));
  return p;
}

// Skips the current test, printing why, when `relative` is not on this machine.
#define HGPT_REQUIRE_DATA(relative)                                                 \
  do {                                                                              \
    if (const std::string why = ::hgpt::testing::MissingData(relative); !why.empty()) \
      GTEST_SKIP() << why;                                                          \
  } while (false)

// A fresh temporary directory for one test.
inline std::filesystem::path TempDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path p = std::filesystem::temp_directory_path() / "hgpt_tests" /
                            (std::string(info->test_suite_name()) + "." + info->name() + "." + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace hgpt::testing
