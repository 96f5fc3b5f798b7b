// The model file container (core/gp/model_archive.h): the bytes of the
// format are pinned, files written before the container was split out load
// and re-save to the same bytes, and RecordReader names the record, block
// and byte offset of every inconsistency.
#include "core/gp/model_archive.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>

#include "core/common/error.h"
#include "core/gp/model_io.h"

namespace hgpt {
namespace {

std::string Hex(const std::string& bytes) {
  std::string out;
  char buf[3];
  for (unsigned char c : bytes) {
    std::snprintf(buf, sizeof(buf), "%02x", c);
    out += buf;
  }
  return out;
}

ModelArchive SmallArchive() {
  ModelArchive a;
  a.settings().emplace_back("writer", "test");
  ModelRecord r;
  r.name = "r";
  r.type = "t";
  r.SetSetting("a", "1");
  MatX m(2, 3);
  m << 1.0, -2.5, 0.125, 3.0, 1e-300, -0.0;
  r.AddMatrix("m", m);
  r.AddInts("i", {-1, 7});
  a.Add(r);
  return a;
}

// The bytes of SmallArchive() as written by format version 1 before the
// container and the model records were split (commit a001ddb): magic,
// version, flags, payload size, CRC, then the payload.
constexpr const char* kSmallArchiveHex =
    "484750544d4f444c01000000000000009600000000000000411d0fcb0c0000007772697465723d746573740a"
    "010000000100000072010000007404000000613d310a02000000010000006d0102000000000000000300000000"
    "000000000000000000f03f000000000000084000000000000004c059f3f8c21f6ea501000000000000c03f0000"
    "00000000008001000000690202000000000000000100000000000000ffffffffffffffff0700000000000000";

TEST(ModelArchiveTest, SerializeWritesThePinnedBytes) {
  const std::string bytes = SmallArchive().Serialize();
  EXPECT_EQ(bytes.size(), 178u);
  EXPECT_EQ(Hex(bytes), kSmallArchiveHex);
  const ModelArchive back =
      ModelArchive::Parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "small");
  EXPECT_EQ(back.Serialize(), bytes);
}

// The fuzz seed was written by the code before the split: it must load, and
// saving what was loaded must give the same bytes.
TEST(ModelArchiveTest, AnOldFileLoadsAndResavesToTheSameBytes) {
  const std::string path = std::string(HGPT_SOURCE_DIR) + "/tests/fuzz/corpus/model/tiny_gpdm.hgm";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  const std::string old_bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const ModelArchive archive = ModelArchive::Load(path);
  EXPECT_EQ(archive.Serialize(), old_bytes);
  // Through the model too: record -> GPDM -> record.
  ModelArchive again;
  again.settings() = archive.settings();
  again.Add(GpdmToRecord(GpdmFromRecord(archive.records().front(), path), kGpdmRecordType));
  EXPECT_EQ(again.Serialize(), old_bytes);
}

TEST(ModelArchiveTest, FormatSettingDoubleRoundTrips) {
  for (double v : {0.1, -1.0 / 3.0, 1e-300, 6.02214076e23, 0.0}) {
    EXPECT_EQ(std::strtod(FormatSettingDouble(v).c_str(), nullptr), v) << v;
  }
  EXPECT_EQ(FormatSettingDouble(0.5), "0.5");
}

// A record as read from a file, so that errors carry byte offsets.
ModelRecord ParsedRecord() {
  const std::string bytes = SmallArchive().Serialize();
  return ModelArchive::Parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "small")
      .records()
      .front();
}

std::string FailureOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected InputError";
  return "";
}

TEST(ModelArchiveTest, RecordReaderReadsCheckedBlocksAndSettings) {
  const ModelRecord r = ParsedRecord();
  const RecordReader in(r, "file.hgm");
  EXPECT_EQ(in.Matrix("m", 2, 3), SmallArchive().records().front().blocks[0].ToMatrix());
  EXPECT_EQ(in.Ints("i", 2, -1, 7), (std::vector<int>{-1, 7}));
  EXPECT_EQ(in.Setting("a"), "1");
  EXPECT_EQ(in.SettingDouble("a"), 1.0);
  EXPECT_EQ(in.SettingOr("b", "x"), "x");
  EXPECT_EQ(in.SettingDoubleOr("b", 4.5), 4.5);
  in.RequireType("t");
}

TEST(ModelArchiveTest, RecordReaderNamesRecordBlockAndOffset) {
  const ModelRecord r = ParsedRecord();
  const RecordReader in(r, "file.hgm");
  const std::string m_at = std::to_string(r.FindBlock("m")->file_offset);
  const std::string i_at = std::to_string(r.FindBlock("i")->file_offset);
  const std::string r_at = std::to_string(r.file_offset);
  EXPECT_EQ(FailureOf([&] { in.Matrix("m", 3, 3); }),
            "file.hgm:" + m_at + ": record 'r': block 'm' is 2 x 3, expected 3 x 3 (byte offset " +
                m_at + ")");
  EXPECT_EQ(FailureOf([&] { in.Matrix("i"); }),
            "file.hgm:" + i_at + ": record 'r': block 'i' has the wrong element type (byte offset " +
                i_at + ")");
  EXPECT_EQ(FailureOf([&] { in.Ints("i", -1, 0, 10); }),
            "file.hgm:" + i_at + ": record 'r': block 'i' value -1 outside [0, 10] (byte offset " +
                i_at + ")");
  EXPECT_EQ(FailureOf([&] { in.Matrix("x"); }),
            "file.hgm:" + r_at + ": record 'r': missing block 'x' (byte offset " + r_at + ")");
  EXPECT_NE(FailureOf([&] { in.Setting("b"); }).find("missing setting 'b'"), std::string::npos);
  EXPECT_NE(FailureOf([&] { in.RequireType("gpdm"); }).find("is a 't' model, expected 'gpdm'"),
            std::string::npos);

  ModelRecord bad = r;
  bad.SetSetting("a", "1x");
  EXPECT_NE(FailureOf([&] { RecordReader(bad, "file.hgm").SettingDouble("a"); })
                .find("setting a='1x' is not a number"),
            std::string::npos);
  EXPECT_NE(FailureOf([&] { RecordReader(bad, "file.hgm").SettingDoubleOr("a", 0.0); })
                .find("setting a='1x' is not a number"),
            std::string::npos);
  bad.blocks[0].f64[4] = std::numeric_limits<double>::infinity();
  EXPECT_NE(FailureOf([&] { RecordReader(bad, "file.hgm").Matrix("m"); })
                .find("block 'm' holds a non-finite value"),
            std::string::npos);
}

// A record built in memory has no offsets: the message says so by leaving
// them out.
TEST(ModelArchiveTest, RecordReaderOnAnUnsavedRecordGivesNoOffset) {
  const ModelRecord r = SmallArchive().records().front();
  try {
    RecordReader(r, "mem").Matrix("x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "mem: record 'r': missing block 'x'");
    EXPECT_EQ(e.line(), -1);
  }
}

}  // namespace
}  // namespace hgpt
