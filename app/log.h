#pragma once
// What hgptrack prints on stderr besides errors (--log-level): progress bars
// and notes at "info" (the default), warnings from "warning" up, and at
// "error" nothing but the error that ends a command. Results (the tables a
// command exists to print) go to stdout whatever the level. -q on a command
// is --log-level warning.

#include <string>

namespace hgpt::app {

enum class LogLevel { kError = 0, kWarning = 1, kInfo = 2 };

// "error", "warning", "info"; throws std::invalid_argument otherwise.
LogLevel ParseLogLevel(const std::string& name);
void SetLogLevel(LogLevel level);
LogLevel CurrentLogLevel();

// "hgptrack: warning: <message>" on stderr, from --log-level warning up.
void Warn(const std::string& message);
// "hgptrack: <message>" on stderr at --log-level info.
void Info(const std::string& message);

}  // namespace hgpt::app
