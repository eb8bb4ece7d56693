#include "fg/common/log.hpp"

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <mutex>

namespace fg::log {
namespace {
std::string g_name = "fg";
Level g_level = Level::kInfo;
std::mutex g_mutex;
const char* level_name(Level l) {
  switch (l) {
    case Level::kDebug: return "debug";
    case Level::kInfo: return "info";
    case Level::kWarn: return "WARN";
    case Level::kError: return "ERROR";
  }
  return "?";
}
}  // namespace

void set_process_name(const std::string& name) { g_name = name; }
void set_level(Level level) { g_level = level; }
const std::string& process_name() { return g_name; }

void logf(Level level, const char* fmt, ...) {
  if (level < g_level) return;
  char msg[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(msg, sizeof msg, fmt, args);
  va_end(args);
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const int ms = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "%02d:%02d:%02d.%03d [%s] %s: %s\n", tm.tm_hour, tm.tm_min, tm.tm_sec, ms,
               g_name.c_str(), level_name(level), msg);
  std::fflush(stderr);
}

}  // namespace fg::log
