#pragma once
// The pieces every 2-D points reader shares (ours, OpenPose, MediaPipe):
// splitting a CSV line, a CSV number that must be finite, and a JSON text
// parsed with its syntax error placed on a line. Errors are InputErrors
// naming the file, the line and the column.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace hgpt::vision {

// The cells of a CSV line split at commas, spaces and tabs around each cell
// trimmed (no quoting: none of the formats quotes).
std::vector<std::string_view> SplitCsv(std::string_view line);

// A whole cell as a finite double; else an InputError at path:line naming
// the column.
double ParseCsvNumber(std::string_view cell, const std::string& path, int64_t line, const std::string& column);

// The 1-based line of a byte offset of `text`.
int64_t LineOfOffset(const std::string& text, size_t offset);

// `text` parsed as JSON; a syntax error is an InputError at the line where
// it is, any other parse failure (a number too large) one naming the file.
nlohmann::json ParseJsonText(const std::string& text, const std::string& path);

}  // namespace hgpt::vision
