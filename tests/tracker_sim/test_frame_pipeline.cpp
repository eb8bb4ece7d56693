// The lockstep tracker's frame pipeline: frames run one at a time in submission order (each tracks from
// the previous estimate), results come back in that order, and the in-flight depth follows the latency.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "fg/tracker_sim/frame_pipeline.hpp"

namespace fg::tracker_sim {
namespace {

TEST(FramePipeline, DepthFollowsTheLatency) {
  const double period = 1000.0 / 60.0;
  EXPECT_EQ(frames_in_flight(35.0, period), 2u);  // needed at tick k+3: out before answering k+2
  EXPECT_EQ(frames_in_flight(2.0 * period, period), 1u);  // usable at tick k+2 exactly
  EXPECT_EQ(frames_in_flight(20.0, period), 1u);
  EXPECT_EQ(frames_in_flight(10.0, period), 0u);  // usable at tick k+1: out before answering k
  EXPECT_EQ(frames_in_flight(0.0, period), 0u);
  EXPECT_EQ(frames_in_flight(100.0, period), 5u);
  EXPECT_THROW(frames_in_flight(-1.0, period), std::invalid_argument);
  EXPECT_THROW(frames_in_flight(35.0, 0.0), std::invalid_argument);
}

TEST(FramePipeline, ThreadedRunsFramesInOrderOneAtATime) {
  FramePipeline<int> dut(true);
  std::atomic<int> running{0};
  std::atomic<int> max_running{0};
  std::vector<int> order;  // written by the worker only, read after every pop
  for (int i = 0; i < 20; ++i) {
    dut.submit([i, &running, &max_running, &order] {
      const int now = ++running;
      max_running = std::max(max_running.load(), now);
      std::this_thread::sleep_for(std::chrono::microseconds(300));
      order.push_back(i);
      --running;
      return i * i;
    });
  }
  EXPECT_GE(dut.in_flight(), 1u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(dut.pop(), i * i);
  EXPECT_EQ(dut.in_flight(), 0u);
  EXPECT_EQ(max_running.load(), 1);
  ASSERT_EQ(order.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
}

TEST(FramePipeline, InlineRunsInSubmitAndErrorsReachPop) {
  FramePipeline<int> dut(false);
  bool ran = false;
  dut.submit([&ran] {
    ran = true;
    return 7;
  });
  EXPECT_TRUE(ran) << "inline: the job runs inside submit()";
  EXPECT_EQ(dut.pop(), 7);
  EXPECT_THROW(dut.pop(), std::logic_error) << "nothing in flight";

  FramePipeline<int> threaded(true);
  threaded.submit([]() -> int { throw std::runtime_error("render failed"); });
  threaded.submit([] { return 3; });
  EXPECT_THROW(threaded.pop(), std::runtime_error);
  EXPECT_EQ(threaded.pop(), 3) << "a failed frame does not stop the pipeline";
}

TEST(FramePipeline, DestructionWaitsForQueuedFrames) {
  std::atomic<int> done{0};
  {
    FramePipeline<int> dut(true);
    for (int i = 0; i < 5; ++i) {
      dut.submit([&done] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return ++done;
      });
    }
  }
  EXPECT_EQ(done.load(), 5);
}

}  // namespace
}  // namespace fg::tracker_sim
