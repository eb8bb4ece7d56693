// A fixed-rate loop on absolute steady_clock deadlines (ros2_control style): deadline k is
// start + k * period, so timing never drifts. If the work of a tick runs past the next deadline, the
// missed deadlines are counted as overruns and skipped: the loop never bursts to catch up.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>

namespace fg {

class FixedRateLoop {
 public:
  using Clock = std::chrono::steady_clock;
  // Waits until the given absolute deadline; the default sleeps (sleep_until). A process passes a waiter
  // that services its LCM bus until the deadline instead of sleeping.
  using Waiter = std::function<void(Clock::time_point deadline)>;

  explicit FixedRateLoop(std::chrono::nanoseconds period, Waiter waiter = {});
  static FixedRateLoop from_rate(double rate_hz, Waiter waiter = {});

  // Blocks until the next deadline (the first call returns at once and starts the schedule).
  // Returns the deadline of the tick that starts now.
  Clock::time_point wait_next();

  std::chrono::nanoseconds period() const { return period_; }
  int64_t ticks() const { return ticks_; }
  // Deadlines missed because a tick's work ran late.
  int64_t overruns() const { return overruns_; }
  // Largest lateness seen at the start of a tick (how late wait_next() returned), microseconds.
  double max_wake_lateness_us() const { return max_lateness_us_; }

 private:
  std::chrono::nanoseconds period_;
  Waiter waiter_;
  bool started_ = false;
  Clock::time_point next_{};
  int64_t ticks_ = 0;
  int64_t overruns_ = 0;
  double max_lateness_us_ = 0.0;
};

}  // namespace fg
