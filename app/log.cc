#include "app/log.h"

#include <atomic>
#include <cstdio>
#include <stdexcept>

namespace hgpt::app {
namespace {
std::atomic<int> g_level{static_cast<int>(LogLevel::kInfo)};
}  // namespace

LogLevel ParseLogLevel(const std::string& name) {
  if (name == "error") return LogLevel::kError;
  if (name == "warning") return LogLevel::kWarning;
  if (name == "info") return LogLevel::kInfo;
  throw std::invalid_argument("unknown log level '" + name + "' (error, warning, info)");
}

void SetLogLevel(LogLevel level) { g_level.store(static_cast<int>(level)); }

LogLevel CurrentLogLevel() { return static_cast<LogLevel>(g_level.load()); }

void Warn(const std::string& message) {
  if (CurrentLogLevel() >= LogLevel::kWarning) std::fprintf(stderr, "hgptrack: warning: %s\n", message.c_str());
}

void Info(const std::string& message) {
  if (CurrentLogLevel() >= LogLevel::kInfo) std::fprintf(stderr, "hgptrack: %s\n", message.c_str());
}

}  // namespace hgpt::app
