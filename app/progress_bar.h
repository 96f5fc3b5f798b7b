#pragma once
// A progress bar on stderr for ProgressCallback (core/common/progress.h).
// On a terminal it redraws one line; otherwise it prints a line at most every
// few seconds so logs stay short.

#include <chrono>
#include <mutex>
#include <string>

#include "core/common/progress.h"

namespace hgpt::app {

class ProgressBar {
 public:
  // Silent when `quiet` or below --log-level info (app/log.h).
  explicit ProgressBar(bool quiet = false);
  ~ProgressBar();
  // The callback to hand to core functions. Thread-safe.
  ProgressCallback Callback();
  void Update(const ProgressEvent& event);
  // Ends the current line.
  void Finish();

 private:
  bool quiet_;
  bool tty_;
  bool line_open_ = false;
  std::string last_stage_;
  long long stage_first_done_ = 0;  // done of the stage's first event (resumed work)
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  std::mutex mutex_;
};

}  // namespace hgpt::app
