// The module boundaries of docs/architecture.md: core <- vision, render <-
// pipeline <- app, with no include running back up; core includes no OpenCV
// or GL headers; pipeline includes no CLI11; app/ holds no per-frame loop
// (it calls the pipeline, which steps the stages).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

// The include target of a line, or "" (plain string work: std::regex makes
// GCC 12 warn inside libstdc++ under the sanitizers).
std::string IncludeTarget(const std::string& l) {
  size_t i = l.find_first_not_of(" \t");
  if (i == std::string::npos || l[i] != '#') return "";
  i = l.find_first_not_of(" \t", i + 1);
  if (i == std::string::npos || l.compare(i, 7, "include") != 0) return "";
  i = l.find_first_of("<\"", i + 7);
  return i == std::string::npos ? "" : l.substr(i + 1);
}

// Calls `check(path, line_number, line)` on every line of every .h/.cc under
// the module folder; returns the number of files.
template <typename Check>
int ForEachLine(const std::string& module, Check check) {
  const std::filesystem::path root = std::filesystem::path(HGPT_SOURCE_DIR) / module;
  EXPECT_TRUE(std::filesystem::exists(root)) << root;
  if (!std::filesystem::exists(root)) return 0;
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const auto ext = entry.path().extension();
    if (ext != ".h" && ext != ".cc") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) check(entry.path().string(), ++n, line);
  }
  return files;
}

void ExpectNoInclude(const std::string& module, const std::vector<std::string>& forbidden) {
  const int files = ForEachLine(module, [&](const std::string& path, int n, const std::string& line) {
    const std::string target = IncludeTarget(line);
    for (const std::string& f : forbidden) EXPECT_NE(target.rfind(f, 0), 0u) << path << ":" << n << ": " << line;
  });
  EXPECT_GT(files, 0) << module;
}

TEST(Layout, CoreIncludesNothingAboveItNorOpenCvOrGl) {
  ExpectNoInclude("core", {"vision/", "render/", "pipeline/", "app/", "opencv2/", "GL/", "GLFW/", "imgui", "CLI/"});
}

TEST(Layout, VisionAndRenderIncludeOnlyCore) {
  ExpectNoInclude("vision", {"render/", "pipeline/", "app/", "CLI/", "GL/", "GLFW/", "imgui"});
  ExpectNoInclude("render", {"vision/", "pipeline/", "app/", "CLI/"});
}

TEST(Layout, PipelineIncludesNoAppNorCli11) { ExpectNoInclude("pipeline", {"app/", "CLI/", "GLFW/", "imgui"}); }

// The per-frame work (reading frames, detecting, filter steps) happens in
// pipeline/: the commands only build options and call it.
TEST(Layout, AppHoldsNoPerFrameLoop) {
  const std::vector<std::string> per_frame = {"->Step(", ".Step(", "->Read(&", ".Read(&", "detector->Process(",
                                              "detector.Process(", "tracker->Step"};
  const int files = ForEachLine("app", [&](const std::string& path, int n, const std::string& line) {
    for (const std::string& f : per_frame) EXPECT_EQ(line.find(f), std::string::npos) << path << ":" << n << ": " << line;
  });
  EXPECT_GT(files, 0);
}

}  // namespace
