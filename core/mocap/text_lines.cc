#include "core/mocap/text_lines.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/common/error.h"
#include "core/common/input_limits.h"

namespace hgpt::mocap_internal {

namespace {
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
}  // namespace

std::vector<TextLine> SplitLines(std::string_view text, const std::string& path, char comment) {
  std::vector<TextLine> lines;
  int64_t number = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    ++number;
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.find('\0') != std::string_view::npos) {
      throw InputError(path, number, "NUL byte: not a text file");
    }
    TextLine out;
    out.number = number;
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && IsSpace(line[i])) ++i;
      const size_t start = i;
      while (i < line.size() && !IsSpace(line[i])) ++i;
      if (i > start) out.tokens.push_back(line.substr(start, i - start));
    }
    if (out.tokens.empty()) continue;
    if (comment != '\0' && out.tokens.front().front() == comment) continue;
    lines.push_back(std::move(out));
  }
  return lines;
}

double ParseNumber(std::string_view token, const std::string& path, int64_t line,
                   std::string_view what, bool allow_infinite) {
  std::string_view t = token;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ptr != t.data() + t.size() || ec == std::errc::invalid_argument) {
    throw InputError(path, line, std::string(what) + ": expected a number, got " + Quote(token));
  }
  if (ec == std::errc::result_out_of_range) {
    throw InputError(path, line, std::string(what) + ": number out of range: " + Quote(token));
  }
  if (std::isnan(value) || (!allow_infinite && std::isinf(value))) {
    throw InputError(path, line, std::string(what) + ": not a finite number: " + Quote(token));
  }
  return value;
}

int64_t ParseCount(std::string_view token, const std::string& path, int64_t line,
                   std::string_view what) {
  int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty() || ec != std::errc() || ptr != token.data() + token.size() || value < 0) {
    throw InputError(path, line,
                     std::string(what) + ": expected a non-negative integer, got " + Quote(token));
  }
  return value;
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  return ReadStreamWithLimit(in, path, kMaxTextInputBytes, "mocap text file (ASF, AMC, BVH)");
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

std::string Quote(std::string_view token) {
  constexpr size_t kMax = 40;
  std::string out = "'";
  for (size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (token.size() > kMax) out += "...";
  return out + "'";
}

}  // namespace hgpt::mocap_internal
