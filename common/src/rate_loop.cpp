#include "fg/common/rate_loop.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace fg {

FixedRateLoop::FixedRateLoop(std::chrono::nanoseconds period, Waiter waiter)
    : period_(period), waiter_(std::move(waiter)) {
  if (period_.count() <= 0) throw std::invalid_argument("FixedRateLoop: period must be > 0");
  if (!waiter_) waiter_ = [](Clock::time_point t) { std::this_thread::sleep_until(t); };
}

FixedRateLoop FixedRateLoop::from_rate(double rate_hz, Waiter waiter) {
  if (!(rate_hz > 0.0) || rate_hz > 1e6) throw std::invalid_argument("FixedRateLoop: rate must be in (0, 1e6] Hz");
  return FixedRateLoop(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz + 0.5)), std::move(waiter));
}

FixedRateLoop::Clock::time_point FixedRateLoop::wait_next() {
  const auto now = Clock::now();
  if (!started_) {
    started_ = true;
    next_ = now + period_;
    ++ticks_;
    return now;
  }
  if (now > next_) {
    // The last tick's work ended after its successor's deadline: skip every missed deadline.
    const int64_t missed = (now - next_) / period_ + 1;
    overruns_ += missed;
    next_ += missed * period_;
  }
  waiter_(next_);
  // The waiter may return early (a signal); finish the wait so the period holds.
  while (Clock::now() < next_) std::this_thread::sleep_until(next_);
  const auto woke = Clock::now();
  max_lateness_us_ = std::max(max_lateness_us_,
                              std::chrono::duration<double, std::micro>(woke - next_).count());
  const auto this_deadline = next_;
  next_ += period_;
  ++ticks_;
  return this_deadline;
}

}  // namespace fg
