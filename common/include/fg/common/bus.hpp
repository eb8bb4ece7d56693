// The LCM bus every process talks through. One Bus per process, used from one thread (the process's
// loop); handlers run inside poll()/wait_until() on that thread.
//
// URL: an explicit url (from a --lcm-url flag) wins, then the LCM_DEFAULT_URL environment variable, then
// kDefaultUrl (UDP multicast with ttl=0: traffic never leaves the host). Unit tests use "memq://".
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include <lcm/lcm-cpp.hpp>

namespace fg {

inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

// Resolves the URL to use: explicit (if non-empty), else $LCM_DEFAULT_URL, else kDefaultLcmUrl.
std::string resolve_lcm_url(const std::string& explicit_url);

class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Bus {
 public:
  // Throws BusError if LCM cannot be initialised on the URL (bad URL, no multicast route, ...).
  explicit Bus(const std::string& url = "");
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  lcm::LCM& lcm() { return *lcm_; }
  const std::string& url() const { return url_; }

  // Encodes and publishes; returns false (and counts) if LCM refused the message.
  template <class Msg>
  bool publish(std::string_view channel, const Msg& msg) {
    const int rc = lcm_->publish(std::string(channel), &msg);
    if (rc != 0) ++publish_failures_;
    return rc == 0;
  }
  bool publish_raw(std::string_view channel, const void* data, unsigned size);

  // Handles every message already waiting, without blocking. Returns the number handled.
  int poll(int max_messages = 10000);
  // Handles messages as they arrive until the deadline passes (steady clock). Returns the number handled.
  // Returns early, after at least one message, if stop_after_one is set.
  int wait_until(std::chrono::steady_clock::time_point deadline, bool stop_after_one = false);
  // Waits at most timeout for one message and handles it; returns 1 if one was handled, 0 on timeout.
  int wait_for(std::chrono::microseconds timeout);

  int64_t publish_failures() const { return publish_failures_; }

 private:
  std::string url_;
  std::unique_ptr<lcm::LCM> lcm_;
  int64_t publish_failures_ = 0;
};

}  // namespace fg
