#include "app/progress_bar.h"

#include "app/log.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace hgpt::app {

ProgressBar::ProgressBar(bool quiet)
    : quiet_(quiet || CurrentLogLevel() < LogLevel::kInfo), tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { Finish(); }

ProgressCallback ProgressBar::Callback() {
  return [this](const ProgressEvent& e) { Update(e); };
}

void ProgressBar::Update(const ProgressEvent& e) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const bool new_stage = e.stage != last_stage_;
  const bool last = e.total > 0 && e.done >= e.total;
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (!new_stage && !last && since < (tty_ ? 0.1 : 5.0)) return;
  if (new_stage) {
    if (line_open_) std::fputc('\n', stderr);
    line_open_ = false;
    start_ = now;
    last_stage_ = e.stage;
    stage_first_done_ = static_cast<long long>(e.done);
  }
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string bar;
  if (e.total > 0) {
    const int width = 30;
    const int filled = std::clamp(static_cast<int>(width * static_cast<double>(e.done) / e.total), 0, width);
    bar.reserve(width + 3);
    bar.append(1, '[').append(filled, '#').append(width - filled, '.').append("] ");
  }
  char buf[256];
  if (e.total > 0) {
    std::snprintf(buf, sizeof buf, "%s %s%lld/%lld", e.stage.c_str(), bar.c_str(),
                  static_cast<long long>(e.done), static_cast<long long>(e.total));
  } else {
    std::snprintf(buf, sizeof buf, "%s %lld", e.stage.c_str(), static_cast<long long>(e.done));
  }
  std::string line = buf;
  if (!e.value_name.empty()) {
    std::snprintf(buf, sizeof buf, "  %s %.6g", e.value_name.c_str(), e.value);
    line += buf;
  }
  std::snprintf(buf, sizeof buf, "  %.1fs", elapsed);
  line += buf;
  // Time left at the stage's rate so far (for an optimiser's iterations, an
  // upper bound: it may stop before its limit).
  const long long done_here = static_cast<long long>(e.done) - stage_first_done_;
  if (e.total > 0 && done_here > 0 && e.done < e.total && elapsed >= 1.0) {
    const double left = elapsed * static_cast<double>(e.total - e.done) / static_cast<double>(done_here);
    if (left >= 120.0) {
      std::snprintf(buf, sizeof buf, "  ~%.0f min left", left / 60.0);
    } else {
      std::snprintf(buf, sizeof buf, "  ~%.0fs left", left);
    }
    line += buf;
  }
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    line_open_ = true;
    if (last) {
      std::fputc('\n', stderr);
      line_open_ = false;
    }
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void ProgressBar::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (line_open_) std::fputc('\n', stderr);
  line_open_ = false;
}

}  // namespace hgpt::app
