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
  const auto period = std::chrono::nanoseconds(5000000);
  std::vector<Clock::time_point> deadlines;
  std::vector<int64_t> overruns;
  for (int i = 0; i < 101; ++i) {
    deadlines.push_back(dut.wait_next());
    overruns.push_back(dut.overruns());
    // Never early: a tick starts at or after its deadline.
    EXPECT_GE(Clock::now(), deadlines.back());
    std::this_thread::sleep_for(1ms);  // work well inside the period
  }
  // Absolute deadlines: each is the previous one plus one period, plus one more for every deadline the
  // loop had to skip (a shared machine may stall a tick; that is counted, never absorbed as drift).
  for (std::size_t i = 1; i < deadlines.size(); ++i) {
    EXPECT_EQ(deadlines[i] - deadlines[i - 1], period * (1 + overruns[i] - overruns[i - 1])) << i;
  }
  EXPECT_EQ(deadlines.back() - deadlines.front(), period * (100 + dut.overruns()));
  EXPECT_EQ(dut.ticks(), 101);
}

TEST(FixedRateLoop, CountsOverrunsAndSkipsMissedTicks) {
  auto dut = fg::FixedRateLoop::from_rate(100.0);  // 10 ms
  const auto period = std::chrono::nanoseconds(10000000);
  dut.wait_next();
  const auto d2 = dut.wait_next();
  const int64_t overruns_before = dut.overruns();
  std::this_thread::sleep_for(35ms);  // a slow tick: misses the next three deadlines (more on a busy machine)
  const auto before = Clock::now();
  const auto d3 = dut.wait_next();
  const auto after = Clock::now();
  const int64_t missed = dut.overruns() - overruns_before;
  const auto d4 = dut.wait_next();
  // Every deadline that passed during the slow tick is counted and skipped, none is run late: the next
  // tick is the first deadline on the grid still ahead when the loop looked (between `before` and `after`).
  EXPECT_GE(missed, 3);
  EXPECT_EQ(d3, d2 + period * (1 + missed));
  EXPECT_GT(d3, before);
  EXPECT_LE(d3 - period, after);
  // No burst: the tick after that waits a whole period (plus any deadline skipped in between, counted).
  EXPECT_EQ(d4 - d3, period * (1 + dut.overruns() - overruns_before - missed));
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
