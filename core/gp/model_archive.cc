#include "core/gp/model_archive.h"

#include <array>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/input_limits.h"

namespace hgpt {
namespace {

constexpr size_t kFileHeaderSize = 28;

std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

// ---- writing ----------------------------------------------------------------

void PutU8(std::string* out, uint8_t v) { out->push_back(static_cast<char>(v)); }
void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void PutU64(std::string* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
void PutString(std::string* out, const std::string& s) {
  PutU32(out, static_cast<uint32_t>(s.size()));
  out->append(s);
}
std::string SettingsText(const std::vector<std::pair<std::string, std::string>>& settings) {
  std::string text;
  for (const auto& [k, v] : settings) text += k + "=" + v + "\n";
  return text;
}
void CheckSetting(const std::string& key, const std::string& value) {
  if (key.empty() || key.find_first_of("=\n") != std::string::npos ||
      value.find('\n') != std::string::npos) {
    throw std::invalid_argument("model setting '" + key + "': keys need no '=' or newline, " +
                                "values no newline");
  }
}

// ---- reading ----------------------------------------------------------------

class Reader {
 public:
  Reader(const uint8_t* data, size_t end, size_t pos, const std::string& source)
      : data_(data), end_(end), pos_(pos), source_(source) {}

  size_t pos() const { return pos_; }
  size_t remaining() const { return end_ - pos_; }
  [[noreturn]] void Fail(size_t at, const std::string& what) const {
    throw InputError(source_, static_cast<int64_t>(at), what);
  }
  void Need(size_t n, const std::string& what) const {
    if (remaining() < n) {
      Fail(pos_, "truncated model file: " + what + " needs " + std::to_string(n) +
                     " bytes at byte offset " + std::to_string(pos_) + ", " +
                     std::to_string(remaining()) + " left");
    }
  }
  uint8_t U8(const std::string& what) {
    Need(1, what);
    return data_[pos_++];
  }
  uint32_t U32(const std::string& what) {
    Need(4, what);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(data_[pos_ + i]) << (8 * i);
    pos_ += 4;
    return v;
  }
  uint64_t U64(const std::string& what) {
    Need(8, what);
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(data_[pos_ + i]) << (8 * i);
    pos_ += 8;
    return v;
  }
  std::string String(const std::string& what) {
    const uint32_t n = U32(what + " length");
    Need(n, what);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }

 private:
  const uint8_t* data_;
  size_t end_;
  size_t pos_;
  const std::string& source_;
};

std::vector<std::pair<std::string, std::string>> ParseSettings(const std::string& text,
                                                               const Reader& reader, size_t at,
                                                               const std::string& context) {
  std::vector<std::pair<std::string, std::string>> settings;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    if (!line.empty()) {
      const size_t eq = line.find('=');
      if (eq == std::string::npos || eq == 0) {
        reader.Fail(at, context + ": header line '" + line.substr(0, 40) +
                            "' is not key=value (byte offset " + std::to_string(at) + ")");
      }
      settings.emplace_back(line.substr(0, eq), line.substr(eq + 1));
    }
    start = end + 1;
  }
  return settings;
}

}  // namespace

uint32_t Crc32(const uint8_t* data, size_t size) {
  static const std::array<uint32_t, 256> table = MakeCrcTable();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string FormatSettingDouble(double value) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", value);
  return buf;
}

// ---- ModelBlock -----------------------------------------------------------------

MatX ModelBlock::ToMatrix() const {
  return Eigen::Map<const MatX>(f64.data(), static_cast<Eigen::Index>(rows),
                                static_cast<Eigen::Index>(cols));
}

// ---- ModelRecord ----------------------------------------------------------------

void ModelRecord::SetSetting(const std::string& key, const std::string& value) {
  CheckSetting(key, value);
  for (auto& kv : settings) {
    if (kv.first == key) {
      kv.second = value;
      return;
    }
  }
  settings.emplace_back(key, value);
}

const std::string* ModelRecord::FindSetting(const std::string& key) const {
  for (const auto& kv : settings) {
    if (kv.first == key) return &kv.second;
  }
  return nullptr;
}

void ModelRecord::AddMatrix(const std::string& block_name, const MatX& m) {
  ModelBlock b;
  b.name = block_name;
  b.type = ModelBlock::Type::kFloat64;
  b.rows = static_cast<uint64_t>(m.rows());
  b.cols = static_cast<uint64_t>(m.cols());
  b.f64.assign(m.data(), m.data() + m.size());
  blocks.push_back(std::move(b));
}

void ModelRecord::AddInts(const std::string& block_name, const std::vector<int>& values) {
  ModelBlock b;
  b.name = block_name;
  b.type = ModelBlock::Type::kInt64;
  b.rows = values.size();
  b.cols = 1;
  b.i64.assign(values.begin(), values.end());
  blocks.push_back(std::move(b));
}

const ModelBlock* ModelRecord::FindBlock(const std::string& block_name) const {
  for (const ModelBlock& b : blocks) {
    if (b.name == block_name) return &b;
  }
  return nullptr;
}

// ---- ModelArchive ---------------------------------------------------------------

void ModelArchive::Add(ModelRecord record) {
  if (index_.count(record.name)) {
    throw std::invalid_argument("model archive already holds a record named '" + record.name + "'");
  }
  index_[record.name] = records_.size();
  records_.push_back(std::move(record));
}

const ModelRecord* ModelArchive::Find(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? nullptr : &records_[it->second];
}

std::string ModelArchive::Serialize() const {
  std::string payload;
  for (const auto& [k, v] : settings_) CheckSetting(k, v);
  PutString(&payload, SettingsText(settings_));
  PutU32(&payload, static_cast<uint32_t>(records_.size()));
  for (const ModelRecord& r : records_) {
    for (const auto& [k, v] : r.settings) CheckSetting(k, v);
    PutString(&payload, r.name);
    PutString(&payload, r.type);
    PutString(&payload, SettingsText(r.settings));
    PutU32(&payload, static_cast<uint32_t>(r.blocks.size()));
    for (const ModelBlock& b : r.blocks) {
      PutString(&payload, b.name);
      PutU8(&payload, static_cast<uint8_t>(b.type));
      PutU64(&payload, b.rows);
      PutU64(&payload, b.cols);
      if (b.type == ModelBlock::Type::kFloat64) {
        if (b.f64.size() != b.rows * b.cols) throw std::invalid_argument("block size mismatch");
        for (double v : b.f64) {
          uint64_t bits = 0;
          std::memcpy(&bits, &v, sizeof(bits));
          PutU64(&payload, bits);
        }
      } else {
        if (b.i64.size() != b.rows * b.cols) throw std::invalid_argument("block size mismatch");
        for (int64_t v : b.i64) PutU64(&payload, static_cast<uint64_t>(v));
      }
    }
  }
  std::string file(kModelMagic, sizeof(kModelMagic));
  PutU32(&file, kModelFormatVersion);
  PutU32(&file, 0);
  PutU64(&file, payload.size());
  PutU32(&file, Crc32(reinterpret_cast<const uint8_t*>(payload.data()), payload.size()));
  file += payload;
  return file;
}

void ModelArchive::Save(const std::string& path) const {
  // Through a temporary and a rename (core/common/atomic_file.h): a save
  // that is killed or fails leaves the old file, never half a model.
  WriteFileAtomically(path, Serialize());
}

ModelArchive ModelArchive::Parse(const uint8_t* data, size_t size, const std::string& source,
                                 bool verify_crc) {
  Reader head(data, size, 0, source);
  head.Need(sizeof(kModelMagic), "the magic bytes");
  if (std::memcmp(data, kModelMagic, sizeof(kModelMagic)) != 0) {
    head.Fail(0, "not an HGPTrack model file (wrong magic bytes at byte offset 0)");
  }
  Reader header(data, size, sizeof(kModelMagic), source);
  const uint32_t version = header.U32("the format version");
  if (version != kModelFormatVersion) {
    header.Fail(8, "unsupported model format version " + std::to_string(version) +
                       " at byte offset 8 (this build reads version " +
                       std::to_string(kModelFormatVersion) + ")");
  }
  const uint32_t flags = header.U32("the flags");
  if (flags != 0) header.Fail(12, "unknown flags " + std::to_string(flags) + " at byte offset 12");
  const uint64_t payload_size = header.U64("the payload size");
  const uint32_t stored_crc = header.U32("the CRC-32");
  if (payload_size != size - kFileHeaderSize) {
    header.Fail(16, payload_size > size - kFileHeaderSize
                        ? "truncated model file: header at byte offset 16 announces " +
                              std::to_string(payload_size) + " payload bytes, " +
                              std::to_string(size - kFileHeaderSize) + " present"
                        : "model file has " +
                              std::to_string(size - kFileHeaderSize - payload_size) +
                              " bytes after the payload announced at byte offset 16");
  }
  const uint32_t crc = Crc32(data + kFileHeaderSize, payload_size);
  if (verify_crc && crc != stored_crc) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "CRC-32 mismatch (stored %08x, computed %08x)", stored_crc,
                  crc);
    header.Fail(24, std::string(buf) + " at byte offset 24: the file is corrupted");
  }

  ModelArchive archive;
  Reader in(data, size, kFileHeaderSize, source);
  {
    const size_t at = in.pos();
    archive.settings_ = ParseSettings(in.String("archive header"), in, at, "archive header");
  }
  const uint32_t num_records = in.U32("the record count");
  for (uint32_t ri = 0; ri < num_records; ++ri) {
    ModelRecord r;
    r.file_offset = static_cast<int64_t>(in.pos());
    const std::string rctx = "record " + std::to_string(ri);
    r.name = in.String(rctx + " name");
    const std::string ctx = "record '" + r.name + "'";
    r.type = in.String(ctx + " type");
    {
      const size_t at = in.pos();
      r.settings = ParseSettings(in.String(ctx + " header"), in, at, ctx);
    }
    const uint32_t num_blocks = in.U32(ctx + " block count");
    for (uint32_t bi = 0; bi < num_blocks; ++bi) {
      ModelBlock b;
      b.file_offset = static_cast<int64_t>(in.pos());
      b.name = in.String(ctx + " block " + std::to_string(bi) + " name");
      const std::string bctx = ctx + " block '" + b.name + "'";
      const uint8_t type = in.U8(bctx + " type");
      if (type != 1 && type != 2) {
        in.Fail(in.pos() - 1, bctx + ": unknown element type " + std::to_string(type) +
                                  " at byte offset " + std::to_string(in.pos() - 1));
      }
      b.type = static_cast<ModelBlock::Type>(type);
      b.rows = in.U64(bctx + " rows");
      b.cols = in.U64(bctx + " cols");
      if (b.rows > kMaxModelBlockDimension || b.cols > kMaxModelBlockDimension) {
        in.Fail(in.pos() - 16, bctx + " is " + std::to_string(b.rows) + " x " + std::to_string(b.cols) +
                                   " at byte offset " + std::to_string(in.pos() - 16) + "; " +
                                   LimitText("a block's rows and columns", kMaxModelBlockDimension, "each"));
      }
      const uint64_t max_elems = in.remaining() / 8;
      if ((b.rows != 0 && b.cols > max_elems / b.rows) || b.rows * b.cols > max_elems) {
        in.Fail(in.pos(), "truncated model file: " + bctx + " announces " +
                              std::to_string(b.rows) + " x " + std::to_string(b.cols) +
                              " elements at byte offset " + std::to_string(in.pos()) + ", " +
                              std::to_string(in.remaining()) + " bytes left");
      }
      const uint64_t n = b.rows * b.cols;
      if (b.type == ModelBlock::Type::kFloat64) {
        b.f64.resize(n);
        for (uint64_t i = 0; i < n; ++i) {
          const uint64_t bits = in.U64(bctx);
          std::memcpy(&b.f64[i], &bits, sizeof(bits));
        }
      } else {
        b.i64.resize(n);
        for (uint64_t i = 0; i < n; ++i) b.i64[i] = static_cast<int64_t>(in.U64(bctx));
      }
      if (r.FindBlock(b.name)) {
        in.Fail(static_cast<size_t>(b.file_offset), bctx + ": duplicate block name at byte offset " +
                                                        std::to_string(b.file_offset));
      }
      r.blocks.push_back(std::move(b));
    }
    if (archive.Find(r.name)) {
      in.Fail(static_cast<size_t>(r.file_offset),
              ctx + ": duplicate record name at byte offset " + std::to_string(r.file_offset));
    }
    archive.Add(std::move(r));
  }
  if (in.remaining() != 0) {
    in.Fail(in.pos(), std::to_string(in.remaining()) +
                          " unexpected bytes after the last record at byte offset " +
                          std::to_string(in.pos()));
  }
  return archive;
}

ModelArchive ModelArchive::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the model file");
  const std::string bytes = ReadStreamWithLimit(in, path, kMaxModelFileBytes, "model file");
  return Parse(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), path);
}

// ---- RecordReader ---------------------------------------------------------------

void RecordReader::Fail(int64_t at, const std::string& what) const {
  const int64_t offset = at >= 0 ? at : record_.file_offset;
  std::string msg = "record '" + record_.name + "': " + what;
  if (offset >= 0) msg += " (byte offset " + std::to_string(offset) + ")";
  throw InputError(source_, offset, msg);
}

void RecordReader::RequireType(const std::string& type) const {
  if (record_.type != type) Fail(-1, "is a '" + record_.type + "' model, expected '" + type + "'");
}

const ModelBlock& RecordReader::Block(const std::string& name, ModelBlock::Type type, int64_t rows,
                                      int64_t cols) const {
  const ModelBlock* b = record_.FindBlock(name);
  if (!b) Fail(-1, "missing block '" + name + "'");
  if (b->type != type) Fail(b->file_offset, "block '" + name + "' has the wrong element type");
  if ((rows >= 0 && b->rows != static_cast<uint64_t>(rows)) ||
      (cols >= 0 && b->cols != static_cast<uint64_t>(cols))) {
    Fail(b->file_offset, "block '" + name + "' is " + std::to_string(b->rows) + " x " +
                             std::to_string(b->cols) + ", expected " +
                             (rows >= 0 ? std::to_string(rows) : std::string("any")) + " x " +
                             (cols >= 0 ? std::to_string(cols) : std::string("any")));
  }
  if (type == ModelBlock::Type::kFloat64) {
    for (double v : b->f64) {
      if (!std::isfinite(v)) Fail(b->file_offset, "block '" + name + "' holds a non-finite value");
    }
  }
  return *b;
}

MatX RecordReader::Matrix(const std::string& name, int64_t rows, int64_t cols) const {
  return Block(name, ModelBlock::Type::kFloat64, rows, cols).ToMatrix();
}

std::vector<int> RecordReader::Ints(const ModelBlock& block, int64_t lo, int64_t hi) const {
  std::vector<int> out;
  out.reserve(block.i64.size());
  for (int64_t v : block.i64) {
    if (v < lo || v > hi) {
      Fail(block.file_offset, "block '" + block.name + "' value " + std::to_string(v) +
                                  " outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                  "]");
    }
    out.push_back(static_cast<int>(v));
  }
  return out;
}

std::vector<int> RecordReader::Ints(const std::string& name, int64_t rows, int64_t lo,
                                    int64_t hi) const {
  return Ints(Block(name, ModelBlock::Type::kInt64, rows, 1), lo, hi);
}

const std::string& RecordReader::Setting(const std::string& key) const {
  const std::string* v = record_.FindSetting(key);
  if (!v) Fail(-1, "missing setting '" + key + "'");
  return *v;
}

std::string RecordReader::SettingOr(const std::string& key, const std::string& fallback) const {
  const std::string* v = record_.FindSetting(key);
  return v ? *v : fallback;
}

double RecordReader::SettingDouble(const std::string& key) const {
  return ParseDouble(key, Setting(key));
}

double RecordReader::SettingDoubleOr(const std::string& key, double fallback) const {
  const std::string* v = record_.FindSetting(key);
  return v ? ParseDouble(key, *v) : fallback;
}

double RecordReader::ParseDouble(const std::string& key, const std::string& value) const {
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || errno == ERANGE) {
    Fail(-1, "setting " + key + "='" + value + "' is not a number");
  }
  if (!std::isfinite(d)) Fail(-1, "setting " + key + "='" + value + "' is not a finite number");
  return d;
}

int64_t RecordReader::SettingInt(const std::string& key, int64_t lo, int64_t hi) const {
  return ParseInt(key, Setting(key), lo, hi);
}

int64_t RecordReader::SettingIntOr(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const {
  const std::string* v = record_.FindSetting(key);
  return v ? ParseInt(key, *v, lo, hi) : fallback;
}

int64_t RecordReader::ParseInt(const std::string& key, const std::string& value, int64_t lo, int64_t hi) const {
  int64_t n = 0;
  const char* first = value.data();
  const char* last = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(first, last, n);
  if (value.empty() || ec != std::errc() || ptr != last) {
    Fail(-1, "setting " + key + "='" + value.substr(0, 40) + "' is not an integer");
  }
  if (n < lo || n > hi) {
    Fail(-1, "setting " + key + "=" + value + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return n;
}

}  // namespace hgpt
