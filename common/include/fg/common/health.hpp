// Publishes a process's health_t on HEALTH at 1 Hz and at once whenever its severity or code changes.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "fg/common/bus.hpp"
#include "fglcm/health_t.hpp"

namespace fg {

class HealthReporter {
 public:
  HealthReporter(Bus& bus, int8_t process);

  // Sets the current condition; publishes at once if severity or code changed (and logs it).
  void set(int8_t severity, int32_t code, const std::string& text);
  void ok() { set(fglcm::health_t::SEV_OK, 0, "ok"); }
  void set_counts(int64_t received, int64_t rejected, int64_t overruns);
  // Publishes if a period has passed since the last publish. utime: the stack time to stamp.
  void tick(int64_t utime);
  void publish_now(int64_t utime);

  int8_t severity() const { return msg_.severity; }
  int32_t code() const { return msg_.code; }
  std::string text() const;

 private:
  Bus& bus_;
  fglcm::health_t msg_{};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_publish_{};
  bool dirty_ = true;
  int64_t last_utime_ = 0;
};

// Copies text into a NUL-padded fixed int8 array (truncating), and back.
void set_text(int8_t* dst, int capacity, const std::string& text);
std::string get_text(const int8_t* src, int capacity);
template <size_t N>
void set_text(int8_t (&dst)[N], const std::string& text) { set_text(dst, static_cast<int>(N), text); }
template <size_t N>
std::string get_text(const int8_t (&src)[N]) { return get_text(src, static_cast<int>(N)); }

}  // namespace fg
