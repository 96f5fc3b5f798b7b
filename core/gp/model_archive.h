#pragma once
// The HGPTrack model file container: a versioned little-endian binary file of
// named records, each a type, key=value settings and named numeric blocks.
// It knows nothing of what a record means; core/gp/model_io.h writes GPDMs
// and GP regressions into records, core/tracking/model_set_io.h a model set.
//
// Layout (all integers little-endian):
//   offset  0: magic "HGPTMODL" (8 bytes)
//   offset  8: uint32 format version (kModelFormatVersion)
//   offset 12: uint32 flags (0)
//   offset 16: uint64 payload size in bytes
//   offset 24: uint32 CRC-32 (IEEE 802.3, as zlib) of the payload
//   offset 28: payload:
//     string archive header ("key=value\n" lines)
//     uint32 number of records, then per record:
//       string name, string type (e.g. "gpdm", "gp_regression"),
//       string header ("key=value\n" lines: training settings, dims, kernels),
//       uint32 number of blocks, then per block:
//         string name, uint8 element type (1 = float64, 2 = int64),
//         uint64 rows, uint64 cols, rows * cols elements (column-major)
//   where string = uint32 byte count + bytes.
// Any damage (truncation, bad CRC, wrong magic or version, duplicate names,
// sizes past core/common/input_limits.h) raises InputError naming the file and the byte offset and record / block
// concerned; RecordReader does the same for a record's contents.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/common/eigen_types.h"

namespace hgpt {

inline constexpr uint32_t kModelFormatVersion = 1;
inline constexpr char kModelMagic[8] = {'H', 'G', 'P', 'T', 'M', 'O', 'D', 'L'};

// CRC-32 (IEEE, reflected, polynomial 0xEDB88320; the zlib/PNG CRC).
uint32_t Crc32(const uint8_t* data, size_t size);

// A setting value for a double that reads back to the same bits ("%.17g").
std::string FormatSettingDouble(double value);

// A named array of a record: float64 or int64, rows x cols, column-major.
struct ModelBlock {
  enum class Type : uint8_t { kFloat64 = 1, kInt64 = 2 };
  std::string name;
  Type type = Type::kFloat64;
  uint64_t rows = 0;
  uint64_t cols = 0;
  std::vector<double> f64;   // used when type == kFloat64
  std::vector<int64_t> i64;  // used when type == kInt64
  int64_t file_offset = -1;  // byte offset of the block when read from a file

  // The float64 elements as a rows x cols matrix. Only for a float64 block
  // whose f64 holds rows * cols values (as read, or as AddMatrix made it).
  MatX ToMatrix() const;
};

// One sub-model: a name unique within the archive, a type, key=value
// settings and named blocks.
struct ModelRecord {
  std::string name;
  std::string type;
  std::vector<std::pair<std::string, std::string>> settings;
  std::vector<ModelBlock> blocks;
  int64_t file_offset = -1;  // byte offset of the record when read from a file

  // Sets (or replaces) a setting. Keys may not contain '=' or newlines,
  // values may not contain newlines (std::invalid_argument).
  void SetSetting(const std::string& key, const std::string& value);
  // The value of a setting, or nullptr.
  const std::string* FindSetting(const std::string& key) const;
  // Adds a float64 block holding m (column-major).
  void AddMatrix(const std::string& block_name, const MatX& m);
  // Adds an int64 column block.
  void AddInts(const std::string& block_name, const std::vector<int>& values);
  // The block with this name, or nullptr.
  const ModelBlock* FindBlock(const std::string& block_name) const;
};

// A set of named records, saved to and loaded from one file.
class ModelArchive {
 public:
  // Archive-level key=value settings (e.g. "writer").
  std::vector<std::pair<std::string, std::string>>& settings() { return settings_; }
  const std::vector<std::pair<std::string, std::string>>& settings() const { return settings_; }

  // Adds a record; throws std::invalid_argument if the name is taken.
  void Add(ModelRecord record);
  // The record with this name, or nullptr.
  const ModelRecord* Find(const std::string& name) const;
  // Every record, in the order added (and written).
  const std::vector<ModelRecord>& records() const { return records_; }

  // The file bytes (header, payload, CRC).
  std::string Serialize() const;
  // Writes Serialize() to path atomically (core/common/atomic_file.h: a
  // temporary beside it, then a rename); throws InputError naming the path
  // when it cannot be written, and `path` is then as it was.
  void Save(const std::string& path) const;

  // Parses file bytes; `source` names the file in error messages. Throws
  // InputError on any damage. verify_crc = false skips only the CRC check
  // (for the fuzzer, so mutated payloads reach the parser).
  static ModelArchive Parse(const uint8_t* data, size_t size, const std::string& source,
                            bool verify_crc = true);
  // Reads and parses a file; throws InputError (also when it cannot be read).
  static ModelArchive Load(const std::string& path);

 private:
  std::vector<std::pair<std::string, std::string>> settings_;
  std::vector<ModelRecord> records_;
  std::map<std::string, size_t> index_;
};

// Checked reads from one record of a file. Every failure is an InputError
// naming `source`, the record and, when the record came from a file, the byte
// offset of the block (or else of the record): "m.hgpm:1234: record 'x':
// block 'A_Y' is 9 x 3, expected 10 x 3 (byte offset 1234)". The reader keeps
// a reference to the record, which must outlive it.
class RecordReader {
 public:
  // Reads `record`; `source` names its file in the errors.
  RecordReader(const ModelRecord& record, std::string source)
      : record_(record), source_(std::move(source)) {}
  RecordReader(ModelRecord&& record, std::string source) = delete;  // would dangle

  // The record read.
  const ModelRecord& record() const { return record_; }

  // Throws the InputError described above; `at` < 0 means the record's own
  // byte offset.
  [[noreturn]] void Fail(int64_t at, const std::string& what) const;
  // Fails unless the record has this type.
  void RequireType(const std::string& type) const;

  // The block `name`, which must have element type `type`, `rows` rows and
  // `cols` columns (-1: any) and, for float64, finite values only.
  const ModelBlock& Block(const std::string& name, ModelBlock::Type type, int64_t rows = -1,
                          int64_t cols = -1) const;
  // A float64 block as a matrix, checked as Block() does.
  MatX Matrix(const std::string& name, int64_t rows = -1, int64_t cols = -1) const;
  // The values of an int64 block, each in [lo, hi] (fails otherwise).
  std::vector<int> Ints(const ModelBlock& block, int64_t lo = std::numeric_limits<int>::min(),
                        int64_t hi = std::numeric_limits<int>::max()) const;
  // An int64 column block (`rows` rows, -1: any) whose values lie in [lo, hi].
  std::vector<int> Ints(const std::string& name, int64_t rows = -1,
                        int64_t lo = std::numeric_limits<int>::min(),
                        int64_t hi = std::numeric_limits<int>::max()) const;

  // A setting that must be present.
  const std::string& Setting(const std::string& key) const;
  // A setting, or `fallback` when it is absent.
  std::string SettingOr(const std::string& key, const std::string& fallback) const;
  // A setting that must be present and be a finite number: strtod must read
  // all of it without overflow, and "inf" and "nan" are refused.
  double SettingDouble(const std::string& key) const;
  // A numeric setting, or `fallback` when it is absent (fails when present
  // but not a finite number).
  double SettingDoubleOr(const std::string& key, double fallback) const;
  // A setting that must be present and be a decimal integer in [lo, hi]
  // (so a damaged file can never overflow the int it becomes).
  int64_t SettingInt(const std::string& key, int64_t lo, int64_t hi) const;
  // The same, or `fallback` when it is absent.
  int64_t SettingIntOr(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const;

 private:
  double ParseDouble(const std::string& key, const std::string& value) const;
  int64_t ParseInt(const std::string& key, const std::string& value, int64_t lo, int64_t hi) const;

  const ModelRecord& record_;
  std::string source_;
};

}  // namespace hgpt
