// Output files: folders made first; failures are InputErrors naming the file.
#include "pipeline/output_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/common/error.h"
#include "tests/test_data.h"

namespace hgpt::pipeline {
namespace {

TEST(OutputFiles, WritesThroughNewFoldersAndReadsBack) {
  const std::filesystem::path dir = testing::TempDir("out");
  const std::string path = (dir / "a" / "b" / "c.json").string();
  const std::string text = std::string("{\"x\": 1}\n") + '\0' + "tail\r\n";
  WriteTextFile(path, text);
  std::ifstream in(path, std::ios::binary);
  std::stringstream back;
  back << in.rdbuf();
  EXPECT_EQ(back.str(), text);
  EXPECT_NO_THROW(MakeParentDirectories(path));   // folders that exist
  EXPECT_NO_THROW(MakeParentDirectories("x.csv"));  // no folder at all
}

TEST(OutputFiles, FailuresNameTheFile) {
  const std::filesystem::path dir = testing::TempDir("bad");
  const std::string blocker = (dir / "plain_file").string();
  WriteTextFile(blocker, "not a folder");
  const std::string under = blocker + "/sub/out.json";  // a folder would have to replace a file
  try {
    WriteTextFile(under, "{}");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(under), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot create the folder"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WriteTextFile(dir.string(), "a folder is not a file"), InputError);
}

}  // namespace
}  // namespace hgpt::pipeline
