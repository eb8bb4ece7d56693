// Lockstep over a real UDP bus: the master ticks at its own rate and at exactly the simulated times its
// participants ask for; participants act when due; a silent participant is dropped; a participant
// whose master falls silent stops.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "fg/common/clock.hpp"
#include "fg/common/lockstep.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fglcm/health_t.hpp"

namespace {

std::string private_udpm_url(int offset) {
  const int port = 40000 + static_cast<int>((getpid() * 7 + offset) % 20000);
  return "udpm://239.255.76.68:" + std::to_string(port) + "?ttl=0";
}

struct Participant {
  std::vector<int64_t> acted;
  std::atomic<bool> stop{false};
  std::string reason;
  void run(const std::string& url, int8_t id, double rate_hz, int max_ticks) {
    fg::Bus bus(url);
    fg::TickSourceOptions o;
    o.mode = fg::ClockMode::kSim;
    o.rate_hz = rate_hz;
    o.participant = id;
    o.master_timeout_s = 0.5;
    auto ticks = fg::make_tick_source(bus, o);
    fg::TickSource::Tick t;
    while (!stop && static_cast<int>(acted.size()) < max_ticks && ticks->next(&t)) {
      acted.push_back(t.utime);
      ticks->done();
    }
    reason = ticks->stop_reason();
  }
};

TEST(Lockstep, MasterTicksExactlyWhenParticipantsAreDue) {
  const std::string url = private_udpm_url(1);
  fg::Bus bus(url);
  fg::LockstepMasterOptions mo;
  mo.participants = {fglcm::health_t::PROC_CONTROLLER, fglcm::health_t::PROC_TRACKER};
  mo.startup_timeout_s = 10.0;
  fg::LockstepMaster dut(bus, mo);

  Participant controller, tracker;
  std::thread a([&] { controller.run(url, fglcm::health_t::PROC_CONTROLLER, 60.0, 1 << 30); });
  std::thread b([&] { tracker.run(url, fglcm::health_t::PROC_TRACKER, 30.0, 1 << 30); });

  const int64_t own_period = 5000;  // the master's own 200 Hz
  int64_t t = 0, own_next = 0;
  std::vector<int64_t> master_times;
  for (int64_t k = 0; t <= 500000; ++k) {
    own_next = (t / own_period + 1) * own_period;
    const auto r = dut.tick(t, k, own_next);
    ASSERT_FALSE(r.stopped);
    ASSERT_TRUE(r.dropped.empty());
    master_times.push_back(t);
    ASSERT_GT(r.earliest_due_utime, t);
    t = r.earliest_due_utime;
  }
  controller.stop = tracker.stop = true;
  // One more tick releases the participants' waits.
  dut.tick(t, static_cast<int64_t>(master_times.size()), t + own_period);
  a.join();
  b.join();

  // The controller (60 Hz) acted at round(k * 16666.67) us exactly, the tracker (30 Hz) every 33333 us.
  ASSERT_GE(controller.acted.size(), 30u);
  for (size_t k = 0; k < 30; ++k) {
    EXPECT_NEAR(controller.acted[k], static_cast<double>(k) * 16667.0, 1.0 * k + 1) << k;
  }
  ASSERT_GE(tracker.acted.size(), 15u);
  for (size_t k = 0; k < 15; ++k) EXPECT_NEAR(tracker.acted[k], static_cast<double>(k) * 33333.0, 1.0 * k + 1);
  // And the master's own 5 ms grid is in its tick times too.
  for (int64_t g = 0; g <= 500000; g += own_period) {
    EXPECT_TRUE(std::find(master_times.begin(), master_times.end(), g) != master_times.end()) << g;
  }
}

TEST(Lockstep, SilentParticipantIsDroppedAndSilentMasterStopsParticipants) {
  const std::string url = private_udpm_url(2);
  fg::Bus bus(url);
  fg::LockstepMasterOptions mo;
  mo.participants = {fglcm::health_t::PROC_CONTROLLER, fglcm::health_t::PROC_TRACKER};
  mo.startup_timeout_s = 5.0;
  mo.ack_timeout_s = 0.3;
  fg::LockstepMaster dut(bus, mo);

  Participant controller, tracker;
  std::thread a([&] { controller.run(url, fglcm::health_t::PROC_CONTROLLER, 100.0, 1 << 30); });
  std::thread b([&] { tracker.run(url, fglcm::health_t::PROC_TRACKER, 100.0, 3); });  // quits after 3 ticks
  int64_t t = 0;
  bool dropped = false;
  for (int64_t k = 0; k < 20; ++k) {
    const auto r = dut.tick(t, k, t + 10000);
    if (!r.dropped.empty()) {
      EXPECT_EQ(r.dropped.front(), int8_t{fglcm::health_t::PROC_TRACKER});
      dropped = true;
    }
    t = r.earliest_due_utime;
  }
  EXPECT_TRUE(dropped);
  EXPECT_EQ(dut.live().size(), 1u);
  EXPECT_EQ(dut.dropped_total(), 1);
  // Now the master falls silent: the controller's tick source gives up after its 0.5 s timeout.
  a.join();
  b.join();
  EXPECT_NE(controller.reason.find("silent"), std::string::npos) << controller.reason;
}

TEST(Lockstep, AParticipantThatLeavesIsNotWaitedFor) {
  const std::string url = private_udpm_url(3);
  fg::Bus bus(url);
  fg::LockstepMasterOptions mo;
  mo.participants = {fglcm::health_t::PROC_CONTROLLER};
  mo.ack_timeout_s = 30.0;  // a wait for the departed participant would show as a stuck test
  fg::LockstepMaster dut(bus, mo);
  std::thread a([&] {
    fg::Bus b(url);
    fg::TickSourceOptions o;
    o.mode = fg::ClockMode::kSim;
    o.rate_hz = 100.0;
    o.participant = fglcm::health_t::PROC_CONTROLLER;
    auto ticks = fg::make_tick_source(b, o);
    fg::TickSource::Tick t;
    for (int i = 0; i < 3 && ticks->next(&t); ++i) ticks->done();
    ticks->leave();
  });
  int64_t t = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int64_t k = 0; k < 50; ++k) {
    const auto r = dut.tick(t, k, t + 10000);
    ASSERT_TRUE(r.dropped.empty());
    t = r.earliest_due_utime;
  }
  a.join();
  EXPECT_TRUE(dut.live().empty());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

// A participant that starts after the master: the master's roll call waits for it, so what the master
// publishes before its first tick (sim_driver: the first truth and motor status) reaches it.
TEST(Lockstep, TheRunStartsOnlyOnceEveryParticipantAnsweredTheRollCall) {
  const std::string url = private_udpm_url(4);
  fg::Bus bus(url);
  fg::LockstepMasterOptions mo;
  mo.participants = {fglcm::health_t::PROC_CONTROLLER};
  mo.startup_timeout_s = 10.0;
  mo.ack_timeout_s = 0.5;
  fg::LockstepMaster dut(bus, mo);
  std::atomic<int> states_before_first_tick{-1};
  std::vector<int64_t> acted;
  std::thread a([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));  // starts late
    fg::Bus b(url);
    int states = 0;
    fg::SafeSubscriber<fglcm::health_t> sub(b, "TEST_STATE");
    sub.set_callback([&](const fglcm::health_t&) { ++states; });
    fg::TickSourceOptions o;
    o.mode = fg::ClockMode::kSim;
    o.rate_hz = 100.0;
    o.participant = fglcm::health_t::PROC_CONTROLLER;
    o.master_timeout_s = 0.5;
    auto ticks = fg::make_tick_source(b, o);
    fg::TickSource::Tick t;
    while (ticks->next(&t)) {
      if (acted.empty()) states_before_first_tick = states;
      acted.push_back(t.utime);
      ticks->done();
    }
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(dut.wait_for_participants().empty());
  EXPECT_GT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.3);
  fglcm::health_t state{};
  state.process = fglcm::health_t::PROC_SIM_DRIVER;
  bus.publish("TEST_STATE", state);
  int64_t t = 0;
  for (int64_t k = 0; k < 30; ++k) {
    const auto r = dut.tick(t, k, t + 10000);
    ASSERT_TRUE(r.dropped.empty()) << "tick " << k;
    t = r.earliest_due_utime;
  }
  a.join();  // the master falls silent: the participant stops after 0.5 s
  EXPECT_EQ(states_before_first_tick.load(), 1);
  ASSERT_GE(acted.size(), 29u);
  EXPECT_EQ(acted.front(), 0);
}

TEST(Clock, ParseMode) {
  EXPECT_EQ(fg::parse_clock_mode("real"), fg::ClockMode::kReal);
  EXPECT_EQ(fg::parse_clock_mode("sim"), fg::ClockMode::kSim);
  EXPECT_THROW(fg::parse_clock_mode("fast"), std::invalid_argument);
  EXPECT_EQ(fg::parse_process_name("controller"), int8_t{fglcm::health_t::PROC_CONTROLLER});
  EXPECT_THROW(fg::parse_process_name("nobody"), std::invalid_argument);
}

}  // namespace
