#pragma once
// Numbers as text, one rule for messages, settings and reports: the shortest
// decimal form that reads back to the same double ("0.5", "1e-06", "579.5"),
// never std::to_string's fixed six decimals ("0.000001" loses 1e-7).

#include <charconv>
#include <string>
#include <system_error>

namespace hgpt {

// The shortest text that parses back to exactly `value`; "nan", "inf", "-inf"
// for the non-finite values.
inline std::string FormatNumber(double value) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (r.ec != std::errc()) return "?";  // cannot happen: 32 chars hold any double's shortest form
  return std::string(buffer, r.ptr);
}

}  // namespace hgpt
