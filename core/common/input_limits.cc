#include "core/common/input_limits.h"

#include <algorithm>
#include <vector>

#include "core/common/error.h"

namespace hgpt {

std::string LimitText(const std::string& what, int64_t limit, const std::string& unit) {
  return "the limit for " + what + " is " + std::to_string(limit) + " " + unit + " (docs/formats.md: Size limits)";
}

std::string ReadStreamWithLimit(std::istream& in, const std::string& path, int64_t max_bytes,
                                const std::string& what) {
  const auto too_large = [&](const std::string& size) {
    throw InputError(path, "the file is " + size + " bytes; " + LimitText("a " + what, max_bytes, "bytes"));
  };
  std::string bytes;
  const std::istream::pos_type start = in.tellg();
  if (start != std::istream::pos_type(-1) && in.seekg(0, std::ios::end)) {
    const std::istream::pos_type end = in.tellg();
    in.seekg(start);
    if (end != std::istream::pos_type(-1) && in) {
      const int64_t size = static_cast<int64_t>(end - start);
      if (size > max_bytes) too_large(std::to_string(size));
      bytes.reserve(static_cast<size_t>(std::max<int64_t>(size, 0)));
    }
  }
  in.clear();
  // In chunks, so a stream that cannot seek (a pipe) is cut at the limit.
  std::vector<char> chunk(1 << 16);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const std::streamsize n = in.gcount();
    if (n <= 0) break;
    if (static_cast<int64_t>(bytes.size()) + n > max_bytes) too_large("more than " + std::to_string(max_bytes));
    bytes.append(chunk.data(), static_cast<size_t>(n));
  }
  if (in.bad()) throw InputError(path, "read error");
  return bytes;
}

}  // namespace hgpt
