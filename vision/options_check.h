#pragma once
// Helpers for the Check(std::string* error) functions of vision/: the
// message names the field and the value, and a caller that passes a null
// `error` (only wants the verdict) gets false without a write through it.

#include <string>

namespace hgpt::vision::internal {

// A number as short text: 0.0002 -> "0.0002", 3.0 -> "3".
inline std::string FormatNumber(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// Stores `message` in *error when error is not null; returns false.
inline bool FailCheck(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

// FailCheck with "<name> must be <rule> (got <value>)".
inline bool FailField(std::string* error, const char* name, const char* rule, double value) {
  return FailCheck(error, std::string(name) + " must be " + rule + " (got " + FormatNumber(value) + ")");
}

}  // namespace hgpt::vision::internal
