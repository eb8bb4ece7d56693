#include "fg/common/health.hpp"

#include <cstring>

#include "fg/common/channels.hpp"
#include "fg/common/log.hpp"

namespace fg {

void set_text(int8_t* dst, int capacity, const std::string& text) {
  std::memset(dst, 0, static_cast<size_t>(capacity));
  const size_t n = std::min(text.size(), static_cast<size_t>(capacity - 1));
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    dst[i] = static_cast<int8_t>(c >= 32 && c < 127 ? c : '?');
  }
}

std::string get_text(const int8_t* src, int capacity) {
  std::string out;
  for (int i = 0; i < capacity && src[i] != 0; ++i) {
    const char c = static_cast<char>(src[i]);
    out.push_back(c >= 32 && c < 127 ? c : '?');
  }
  return out;
}

HealthReporter::HealthReporter(Bus& bus, int8_t process) : bus_(bus), start_(std::chrono::steady_clock::now()) {
  msg_.process = process;
  msg_.severity = fglcm::health_t::SEV_OK;
  set_text(msg_.text, "starting");
}

void HealthReporter::set(int8_t severity, int32_t code, const std::string& text) {
  const bool changed = severity != msg_.severity || code != msg_.code;
  msg_.severity = severity;
  msg_.code = code;
  set_text(msg_.text, text);
  if (changed) {
    if (severity >= fglcm::health_t::SEV_FAULT) {
      FG_LOG_ERROR("health: fault %d: %s", code, text.c_str());
    } else if (severity == fglcm::health_t::SEV_WARN) {
      FG_LOG_WARN("health: warning %d: %s", code, text.c_str());
    } else {
      FG_LOG_INFO("health: ok (%s)", text.c_str());
    }
    dirty_ = true;
    publish_now(last_utime_);
  }
}

void HealthReporter::set_counts(int64_t received, int64_t rejected, int64_t overruns) {
  msg_.messages_received = received;
  msg_.messages_rejected = rejected;
  msg_.overruns = overruns;
}

void HealthReporter::tick(int64_t utime) {
  last_utime_ = utime;
  const auto now = std::chrono::steady_clock::now();
  if (dirty_ || now - last_publish_ >= std::chrono::seconds(1)) publish_now(utime);
}

void HealthReporter::publish_now(int64_t utime) {
  msg_.utime = utime;
  msg_.uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  bus_.publish(channels::kHealth, msg_);
  last_publish_ = std::chrono::steady_clock::now();
  dirty_ = false;
}

std::string HealthReporter::text() const { return get_text(msg_.text); }

}  // namespace fg
