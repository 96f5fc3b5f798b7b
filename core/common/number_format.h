#pragma once
// Numbers as text, one rule for messages, settings and reports: the shortest
// decimal form that reads back to the same double ("0.5", "0.0002", "579.5"),
// never std::to_string's fixed six decimals ("0.000001" loses 1e-7).

#include <charconv>
#include <string>
#include <system_error>

namespace hgpt {

// The shortest text that parses back to exactly `value`, in plain decimals
// for 1e-5 <= |value| < 1e15 ("0.0002", "579.5", "3") and with an exponent
// beyond ("1e-07"); "nan", "inf", "-inf" for the non-finite values.
inline std::string FormatNumber(double value) {
  char buffer[48];
  const double a = value < 0 ? -value : value;
  const bool plain = a == 0.0 || (a >= 1e-5 && a < 1e15);
  const std::to_chars_result r = plain ? std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed)
                                       : std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (r.ec != std::errc()) return "?";  // cannot happen: 48 chars hold any double's shortest form
  return std::string(buffer, r.ptr);
}

}  // namespace hgpt
