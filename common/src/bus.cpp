#include "fg/common/bus.hpp"

#include <poll.h>
#include <time.h>

#include <cerrno>
#include <cstdlib>

namespace fg {

std::string resolve_lcm_url(const std::string& explicit_url) {
  if (!explicit_url.empty()) return explicit_url;
  const char* env = std::getenv("LCM_DEFAULT_URL");
  if (env != nullptr && env[0] != '\0') return env;
  return kDefaultLcmUrl;
}

Bus::Bus(const std::string& url) : url_(resolve_lcm_url(url)) {
  lcm_ = std::make_unique<lcm::LCM>(url_);
  if (!lcm_->good()) {
    throw BusError("cannot open the LCM bus at '" + url_ +
                   "' (for udpm on loopback check that multicast is allowed; tests use memq://)");
  }
}

bool Bus::publish_raw(std::string_view channel, const void* data, unsigned size) {
  const int rc = lcm_->publish(std::string(channel), data, size);
  if (rc != 0) ++publish_failures_;
  return rc == 0;
}

int Bus::poll(int max_messages) {
  int handled = 0;
  while (handled < max_messages) {
    const int rc = lcm_->handleTimeout(0);
    if (rc <= 0) break;
    ++handled;
  }
  return handled;
}

int Bus::wait_for(std::chrono::microseconds timeout) {
  const int fd = lcm_->getFileno();
  pollfd pfd{fd, POLLIN, 0};
  // poll() has millisecond resolution; round up so a short wait still waits.
  const int ms = static_cast<int>((timeout.count() + 999) / 1000);
  const int rc = ::poll(&pfd, 1, ms < 0 ? 0 : ms);
  if (rc > 0 && (pfd.revents & POLLIN)) {
    return lcm_->handleTimeout(0) > 0 ? 1 : 0;
  }
  return 0;  // timeout or EINTR (shutdown is seen by the caller's loop)
}

int Bus::wait_until(std::chrono::steady_clock::time_point deadline, bool stop_after_one) {
  int handled = poll();
  if (stop_after_one && handled > 0) return handled;
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    // Waiting in poll() with millisecond granularity could overshoot a deadline by up to 1 ms; for the last
    // millisecond sleep precisely instead and pick up messages right after.
    if (left < std::chrono::microseconds(1000)) {
      struct timespec ts{0, static_cast<long>(left.count()) * 1000L};
      nanosleep(&ts, nullptr);
      handled += poll();
      break;
    }
    const int n = wait_for(left - std::chrono::microseconds(1000));
    if (n > 0) {
      handled += n + poll();
      if (stop_after_one) break;
    }
  }
  return handled;
}

}  // namespace fg
