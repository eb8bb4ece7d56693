// Minimal process logging to stderr: one line per event, prefixed with the process name, level and
// wall time, flushed at once so nothing is lost when a process is killed.
#pragma once

#include <string>

namespace fg::log {

enum class Level { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

void set_process_name(const std::string& name);
void set_level(Level level);
const std::string& process_name();

void logf(Level level, const char* fmt, ...) __attribute__((format(printf, 2, 3)));

}  // namespace fg::log

#define FG_LOG_DEBUG(...) ::fg::log::logf(::fg::log::Level::kDebug, __VA_ARGS__)
#define FG_LOG_INFO(...) ::fg::log::logf(::fg::log::Level::kInfo, __VA_ARGS__)
#define FG_LOG_WARN(...) ::fg::log::logf(::fg::log::Level::kWarn, __VA_ARGS__)
#define FG_LOG_ERROR(...) ::fg::log::logf(::fg::log::Level::kError, __VA_ARGS__)
