// The build version: the project version and where the build came from
// (cmake/HgptBuildVersion.cmake).
#include "core/common/version.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace hgpt {
namespace {

TEST(BuildVersion, IsTheProjectVersionAndItsSource) {
  const std::string v = BuildVersion();
  EXPECT_TRUE(std::regex_match(ProjectVersion(), std::regex(R"(\d+\.\d+\.\d+)"))) << ProjectVersion();
  EXPECT_EQ(v.rfind(ProjectVersion() + " (", 0), 0u) << v;
  // git describe --always --dirty --tags: a tag or an abbreviated hash, then
  // optionally -N-g<hash> and -dirty.
  EXPECT_TRUE(std::regex_match(v, std::regex(R"(\d+\.\d+\.\d+ \((git [0-9A-Za-z._/+-]+|no git)\))"))) << v;
}

}  // namespace
}  // namespace hgpt
