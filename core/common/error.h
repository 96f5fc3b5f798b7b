#pragma once
// Errors raised by input that the user controls (files, videos, models,
// settings). The app turns them into one line on stderr and a non-zero exit.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace hgpt {

// An error in an input file. The message names the file and, when known, the
// 1-based line (or byte offset for binary files): "file.amc:12: expected ...".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& path, int64_t line, const std::string& what)
      : std::runtime_error(Format(path, line, what)), path_(path), line_(line) {}
  InputError(const std::string& path, const std::string& what)
      : InputError(path, -1, what) {}

  const std::string& path() const { return path_; }
  // 1-based line, or -1 when the error is not tied to a line.
  int64_t line() const { return line_; }

 private:
  static std::string Format(const std::string& path, int64_t line, const std::string& what) {
    std::string s = path.empty() ? std::string("<input>") : path;
    // Appends rather than "literal" + string: GCC 12 warns falsely (-Wrestrict,
    // PR 105329) on that form once inlined.
    if (line >= 0) s.append(":").append(std::to_string(line));
    return s.append(": ").append(what);
  }
  std::string path_;
  int64_t line_;
};

// Options that fail Check(); thrown by constructors (docs/conventions.md, section "Options and errors").
class OptionsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws OptionsError with the message of options.Check() when it fails.
template <typename Options>
void ThrowIfInvalid(const Options& options) {
  std::string error;
  if (!options.Check(&error)) throw OptionsError(error);
}

}  // namespace hgpt
