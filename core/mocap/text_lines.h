#pragma once
// Line and token helpers shared by the ASF, AMC and BVH parsers (internal
// to core/mocap). Every failure is an InputError naming the file and line.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hgpt::mocap_internal {

// One line split into whitespace-separated tokens ('\r' counts as space).
struct TextLine {
  int64_t number = 0;  // 1-based line number
  std::vector<std::string_view> tokens;
};

// Splits text into non-empty lines of tokens. Lines whose first token starts
// with `comment` (when non-zero) are dropped. Throws InputError on NUL bytes
// (a binary file), naming the line.
std::vector<TextLine> SplitLines(std::string_view text, const std::string& path, char comment);

// Parses a finite decimal number; throws InputError(path, line, ...) naming
// `what` when the token is not one, or is NaN/inf (unless allow_infinite).
double ParseNumber(std::string_view token, const std::string& path, int64_t line,
                   std::string_view what, bool allow_infinite = false);

// Parses a non-negative integer that fits an int64.
int64_t ParseCount(std::string_view token, const std::string& path, int64_t line,
                   std::string_view what);

// Reads a whole file; throws InputError(path, "cannot open ...") when it
// cannot be read, and when it is larger than kMaxTextInputBytes
// (core/common/input_limits.h).
std::string ReadTextFile(const std::string& path);

// Lower-case ASCII copy.
std::string Lower(std::string_view s);

// A token shortened for messages ("'HIERARCHY'"), with non-printable bytes
// escaped so binary input does not garble the one-line error.
std::string Quote(std::string_view token);

}  // namespace hgpt::mocap_internal
