// The fixed-rate loop holds its period on absolute deadlines, counts overruns when a tick is slow and
// skips the missed deadlines instead of bursting.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

#include "fg/common/rate_loop.hpp"

namespace {
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

TEST(FixedRateLoop, HoldsItsPeriodWithoutDrift) {
  auto dut = fg::FixedRateLoop::from_rate(200.0);  // 5 ms
  std::vector<Clock::time_point> starts;
  for (int i = 0; i < 101; ++i) {
    dut.wait_next();
    starts.push_back(Clock::now());
    std::this_thread::sleep_for(1ms);  // work well inside the period
  }
  const double total_ms = std::chrono::duration<double, std::milli>(starts.back() - starts.front()).count();
  // 100 periods of 5 ms: absolute deadlines mean the total does not drift by the work's duration.
  EXPECT_NEAR(total_ms, 500.0, 10.0);
  EXPECT_EQ(dut.overruns(), 0);
  EXPECT_EQ(dut.ticks(), 101);
}

TEST(FixedRateLoop, CountsOverrunsAndSkipsMissedTicks) {
  auto dut = fg::FixedRateLoop::from_rate(100.0);  // 10 ms
  dut.wait_next();
  dut.wait_next();
  std::this_thread::sleep_for(35ms);  // a slow tick: misses the next three deadlines
  const auto before = Clock::now();
  dut.wait_next();
  const auto after_first = Clock::now();
  dut.wait_next();
  const auto after_second = Clock::now();
  EXPECT_GE(dut.overruns(), 3);
  EXPECT_LE(dut.overruns(), 4);
  // No burst: the tick after the overrun waits for a future deadline, and the one after a whole period.
  const double gap_ms = std::chrono::duration<double, std::milli>(after_second - after_first).count();
  const double first_wait_ms = std::chrono::duration<double, std::milli>(after_first - before).count();
  EXPECT_GE(gap_ms, 8.0);
  EXPECT_LE(first_wait_ms, 10.5);
}

TEST(FixedRateLoop, UsesTheWaiterForIdleTime) {
  int calls = 0;
  auto dut = fg::FixedRateLoop::from_rate(500.0, [&](Clock::time_point deadline) {
    ++calls;
    std::this_thread::sleep_until(deadline);
  });
  for (int i = 0; i < 5; ++i) dut.wait_next();
  EXPECT_EQ(calls, 4);  // the first tick starts at once
}

TEST(FixedRateLoop, RejectsBadRates) {
  EXPECT_THROW(fg::FixedRateLoop::from_rate(0.0), std::invalid_argument);
  EXPECT_THROW(fg::FixedRateLoop::from_rate(-5.0), std::invalid_argument);
  EXPECT_THROW(fg::FixedRateLoop::from_rate(std::nan("")), std::invalid_argument);
}

}  // namespace
