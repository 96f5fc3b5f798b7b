#pragma once
// The failure branch of every Options::Check() (docs/style.md: Options and
// errors): one helper in place of a hand-written lambda per struct, and the
// one place that guards against a null `error` pointer.
//
//   bool FooOptions::Check(std::string* error) const {
//     const OptionFailure fail(error, "FooOptions: ");
//     if (size <= 0) return fail("size must be > 0 (got " + std::to_string(size) + ")");
//     return true;
//   }

#include <string>
#include <utility>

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

}  // namespace hgpt
