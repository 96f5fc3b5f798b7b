#pragma once
// The failure branch of every Options::Check() (docs/conventions.md, section
// "Options and errors"): one helper in place of a hand-written lambda per struct, and the
// one place that guards against a null `error` pointer.
//
//   bool FooOptions::Check(std::string* error) const {
//     const OptionFailure fail(error, "FooOptions: ");
//     if (size <= 0) return fail("size must be > 0 (got " + std::to_string(size) + ")");
//     return true;
//   }

#include <string>
#include <utility>

#include "core/common/number_format.h"

namespace hgpt {

class OptionFailure {
 public:
  // `error` may be null: Check() then only gives its verdict.
  explicit OptionFailure(std::string* error, std::string prefix = {}) : error_(error), prefix_(std::move(prefix)) {}
  // Sets *error to prefix + message (when error is not null); returns false.
  bool operator()(const std::string& message) const {
    if (error_ != nullptr) *error_ = prefix_ + message;
    return false;
  }

 private:
  std::string* error_;
  std::string prefix_;
};

// Stores `message` in *error when error is not null; returns false.
inline bool FailCheck(std::string* error, const std::string& message) { return OptionFailure(error)(message); }

// FailCheck with "<name> must be <rule> (got <value>)".
inline bool FailField(std::string* error, const char* name, const char* rule, double value) {
  return FailCheck(error, std::string(name) + " must be " + rule + " (got " + FormatNumber(value) + ")");
}

}  // namespace hgpt
