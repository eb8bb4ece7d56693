// The driver core against four virtual XM430s on a pty: the full command/status cycle, clamping and
// rejects, stale-command stop within the configured time, every injected fault detected, counted and
// reported with the driver recovering, overload/overheat latched until the torque-edge reset, a lost
// servo, and the bus watchdog after a stall.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <thread>

#include "fg/hw_driver/config.hpp"
#include "fg/hw_driver/driver_core.hpp"
#include "fg/hw_driver/dxl/status.hpp"
#include "fg/hw_driver/dxl/units.hpp"
#include "fg/hw_driver/virtual_servo_bus.hpp"

namespace fg::hw_driver {
namespace {

namespace x = dxl::xm430;
using namespace std::chrono_literals;

HwDriverConfig test_config() {
  HwDriverConfig c;
  c.reply_timeout_margin_s = 0.010;  // generous: the test machine is shared and the pty thread may wake late
  c.command_timeout_s = 0.1;
  c.max_consecutive_errors = 10;
  return c;
}

struct Rig {
  explicit Rig(HwDriverConfig cfg = test_config())
      : plant(std::make_shared<FirstOrderPlant>(4)),
        vbus(VirtualBusOptions{}, plant),
        port(vbus.device_path(), 1000000),
        bus(port, 0.0, cfg.reply_timeout_margin_s),
        dut(bus, [&] { cfg.port = vbus.device_path(); return cfg; }()) {
    // The hand powers up near its slack offsets (command 0), as the real one is assembled.
    for (std::size_t m = 0; m < 4; ++m) plant->set_position(m, dxl::ticks_to_rad(cfg.motors[m].slack_offset_ticks));
    std::this_thread::sleep_for(5ms);
    dut.start(Clock::now());
  }
  // Runs bus cycles at the configured rate for `duration`; `each` runs before every cycle. Records how
  // late the latest cycle started (longest_late): a stalled test process misses reply deadlines that the
  // driver then rightly counts.
  void run(Clock::duration duration, const std::function<void(Clock::time_point)>& each = {}) {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / dut.config().rate_hz));
    auto next = Clock::now();
    const auto end = next + duration;
    longest_late = Clock::duration::zero();
    while (Clock::now() < end) {
      const auto now = Clock::now();
      longest_late = std::max(longest_late, now - next);
      if (each) each(now);
      dut.cycle(now);
      next += period;
      std::this_thread::sleep_until(next);
    }
  }
  std::int64_t reg(std::uint8_t id, const dxl::Register& r) {
    std::int64_t v = 0;
    vbus.with_servo(id, [&](VirtualServo& s) { v = s.reg(r); });
    return v;
  }
  bool reports_contain(const std::string& needle) {
    for (const auto& r : dut.take_reports()) {
      log.push_back(r);
    }
    for (const auto& r : log) {
      if (r.find(needle) != std::string::npos) return true;
    }
    return false;
  }
  std::shared_ptr<FirstOrderPlant> plant;
  VirtualServoBus vbus;
  SerialPort port;
  HandBus bus;
  HandDriver dut;
  std::vector<std::string> log;
  Clock::duration longest_late = Clock::duration::zero();  // of the last run()
};

// No bus errors since `before` in the last run(), unless a cycle of it started later than the reply
// deadline: then the test process itself was stalled (once the whole machine, long enough for a servo's
// 100 ms bus watchdog to trip), and the timeouts the driver counts are right.
void expect_no_new_bus_errors(Rig& rig, std::int64_t before) {
  const std::int64_t errors = rig.dut.status().bus_errors - before;
  const double late_ms = std::chrono::duration<double, std::milli>(rig.longest_late).count();
  const std::string last = rig.reports_contain("") ? rig.log.back() : "";
  if (late_ms < 1e3 * rig.dut.config().reply_timeout_margin_s) {
    EXPECT_EQ(errors, 0) << last;
  } else {
    EXPECT_LE(errors, 8) << "a cycle started " << late_ms << " ms late; " << last;
  }
}

CommandIn command(std::int64_t seq, std::array<double, 4> goals, bool torque = true) {
  CommandIn c;
  c.seq = seq;
  c.goal_position = goals;
  c.torque_enable = {torque, torque, torque, torque};
  return c;
}

// A controller at 60 Hz: a new command every 1/60 s with increasing seq.
struct Controller {
  std::array<double, 4> goals{};
  bool torque = true;
  bool active = true;
  std::int64_t seq = 0;
  Clock::time_point last{};
  void operator()(HandDriver& d, Clock::time_point now) {
    if (!active || now - last < 16ms) return;
    last = now;
    d.on_command(command(++seq, goals, torque), now);
  }
};

TEST(HandDriver, StartConfiguresEveryServo) {
  Rig rig;
  for (std::uint8_t id = 1; id <= 4; ++id) {
    EXPECT_EQ(rig.reg(id, x::kOperatingMode), x::kModeCurrentBasedPosition);
    EXPECT_EQ(rig.reg(id, x::kReturnDelayTime), 0);
    EXPECT_EQ(rig.reg(id, x::kBusWatchdog), 5);  // 100 ms in 20 ms units
    EXPECT_EQ(rig.reg(id, x::kTorqueEnable), 0);  // limp until commanded
  }
  EXPECT_EQ(rig.reg(2, x::kGoalCurrent), dxl::amps_to_current_raw(0.70));
  EXPECT_EQ(rig.dut.state(), DriverState::kStarting);
  EXPECT_EQ(rig.dut.health(Clock::now()).severity, 0);
}

TEST(HandDriver, StartFailsClearlyWhenAServoIsMissing) {
  auto plant = std::make_shared<FirstOrderPlant>(4);
  VirtualServoBus vbus(VirtualBusOptions{}, plant);
  SerialPort port(vbus.device_path(), 1000000);
  HandBus bus(port, 0.0, 0.005);
  HwDriverConfig cfg = test_config();
  cfg.motors[2].id = 9;
  HandDriver dut(bus, cfg);
  try {
    dut.start(Clock::now());
    FAIL() << "start() should throw";
  } catch (const DriverStartError& e) {
    EXPECT_NE(std::string(e.what()).find("servo 9 (finger_4) did not answer a ping"), std::string::npos) << e.what();
  }
}

TEST(HandDriver, FullCommandStatusCycleForFourServos) {
  Rig rig;
  Controller ctl;
  ctl.goals = {0.5, 1.0, 1.5, -0.4};
  std::int64_t last_seq = 0;
  bool seq_increasing = true;
  rig.run(800ms, [&](Clock::time_point now) {
    ctl(rig.dut, now);
    seq_increasing = seq_increasing && rig.dut.status().seq == last_seq;
    last_seq = rig.dut.status().seq + 1;
  });
  const StatusOut& s = rig.dut.status();
  EXPECT_EQ(s.state, DriverState::kOk);
  for (std::size_t m = 0; m < 4; ++m) {
    EXPECT_NEAR(s.present_position[m], ctl.goals[m], 0.01) << "motor " << m;
    EXPECT_TRUE(s.torque_enabled[m]);
    EXPECT_EQ(s.hardware_error[m], 0);
  }
  EXPECT_EQ(s.last_command_seq, ctl.seq);
  expect_no_new_bus_errors(rig, 0);
  EXPECT_EQ(s.commands_rejected, 0);
  EXPECT_GT(s.bus_rate_hz, 100.0);  // a floor: hw_driver_bench measures the sustained rate
  // The goal on the wire is the slack offset plus the commanded angle in ticks.
  EXPECT_EQ(rig.reg(3, x::kGoalPosition), 2048 + dxl::rad_to_ticks(1.5));
  // A moving motor reports velocity and current with the right sign.
  ctl.goals[1] = 2.0;
  bool saw_motion = false;
  rig.run(150ms, [&](Clock::time_point now) {
    ctl(rig.dut, now);
    saw_motion = saw_motion || (rig.dut.status().present_velocity[1] > 0.5 && rig.dut.status().present_current[1] > 0.1);
  });
  EXPECT_TRUE(saw_motion);
  EXPECT_LT(rig.dut.last_cycle().bus_time_us, 2000.0);
}

CommandIn c2_from(CommandIn c, std::int64_t seq) {
  c.seq = seq;
  return c;
}

TEST(HandDriver, ClampsAndRejectsAreCounted) {
  Rig rig;
  const auto now = Clock::now();
  CommandIn c = command(1, {10.0, -5.0, 0.5, 0.0});
  c.current_limit[2] = 5.0;      // above the 3.21 A cap
  c.profile_velocity[3] = 50.0;  // above 4.82 rad/s
  EXPECT_TRUE(rig.dut.on_command(c, now));
  EXPECT_TRUE(rig.dut.on_command(command(5, {0.1, 0.1, 0.1, 0.1}), now));  // nothing to clamp
  EXPECT_TRUE(rig.dut.on_command(c2_from(c, 6), now));
  EXPECT_EQ(rig.dut.goal_ticks(0), 2048 + dxl::rad_to_ticks(2.3));
  EXPECT_EQ(rig.dut.goal_ticks(1), 2048 + dxl::rad_to_ticks(-0.3));
  CommandIn nan = command(7, {std::nan(""), 0, 0, 0});
  EXPECT_FALSE(rig.dut.on_command(nan, now));
  CommandIn neg = command(8, {0, 0, 0, 0});
  neg.current_limit[0] = -1.0;
  EXPECT_FALSE(rig.dut.on_command(neg, now));
  EXPECT_FALSE(rig.dut.on_command(command(6, {0, 0, 0, 0}), now));  // seq not above 6
  rig.dut.count_rejected();                                          // one rejected by the subscriber
  const StatusOut& s = rig.dut.cycle(Clock::now());
  EXPECT_EQ(s.commands_clamped, 2);  // commands with a clamped value, as sim_driver counts
  EXPECT_EQ(s.commands_rejected, 4);
  EXPECT_EQ(s.last_command_seq, 6);
  EXPECT_TRUE(rig.reports_contain("rejected: motor 0 has a non-finite"));
}

TEST(HandDriver, StaleCommandsHoldWithinTheConfiguredTime) {
  Rig rig;
  Controller ctl;
  ctl.goals = {1.0, 1.0, 1.0, 0.2};
  rig.run(300ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  ASSERT_EQ(rig.dut.state(), DriverState::kOk);
  const auto last_command = ctl.last;
  ctl.active = false;
  // The stop is exact in the driver's own clock: the first cycle more than command_timeout_s after the last
  // command holds, the one before it did not (how late a shared machine runs the cycles does not matter).
  std::vector<Clock::time_point> cycles;  // the time of every cycle run so far
  std::size_t stop_cycle = 0;            // index of the cycle that switched to hold
  rig.run(300ms, [&](Clock::time_point now) {
    if (stop_cycle == 0 && !cycles.empty() && rig.dut.state() == DriverState::kStaleHold) stop_cycle = cycles.size() - 1;
    cycles.push_back(now);
  });
  ASSERT_GE(stop_cycle, 1u);
  const double latency = std::chrono::duration<double>(cycles[stop_cycle] - last_command).count();
  const double before_stop = std::chrono::duration<double>(cycles[stop_cycle - 1] - last_command).count();
  EXPECT_GT(latency, 0.1) << "stale stop after " << latency << " s";
  EXPECT_LE(before_stop, 0.1) << "the cycle at " << before_stop << " s should have held already";
  // Hold: torque stays on, the last goals stay.
  for (std::size_t m = 0; m < 4; ++m) EXPECT_TRUE(rig.dut.status().torque_enabled[m]);
  EXPECT_NEAR(rig.dut.status().present_position[0], 1.0, 0.01);
  EXPECT_EQ(rig.dut.health(Clock::now()).code, health_code::kStaleHold);
  // A fresh command (a restarted controller may start its seq again) resumes.
  ctl.active = true;
  ctl.seq = 0;
  rig.run(50ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  EXPECT_EQ(rig.dut.state(), DriverState::kOk);
}

TEST(HandDriver, StaleCommandsTorqueOffPolicy) {
  HwDriverConfig cfg = test_config();
  cfg.stale_policy = StalePolicy::kTorqueOff;
  cfg.command_timeout_s = 0.05;
  Rig rig(cfg);
  Controller ctl;
  ctl.goals = {0.5, 0.5, 0.5, 0.0};
  rig.run(200ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  ASSERT_EQ(rig.reg(1, x::kTorqueEnable), 1);
  const auto last_command = ctl.last;
  ctl.active = false;
  // As above, in the driver's own clock: the first stale cycle writes torque off to every servo.
  std::vector<Clock::time_point> cycles;
  std::size_t off_cycle = 0;
  rig.run(200ms, [&](Clock::time_point now) {
    if (off_cycle == 0 && !cycles.empty() && rig.reg(1, x::kTorqueEnable) == 0 && rig.reg(4, x::kTorqueEnable) == 0) {
      off_cycle = cycles.size() - 1;
    }
    cycles.push_back(now);
  });
  ASSERT_GE(off_cycle, 1u);
  const double latency = std::chrono::duration<double>(cycles[off_cycle] - last_command).count();
  const double before_off = std::chrono::duration<double>(cycles[off_cycle - 1] - last_command).count();
  EXPECT_GT(latency, 0.05) << "torque-off after " << latency << " s";
  EXPECT_LE(before_off, 0.05) << "the cycle at " << before_off << " s should have turned torque off already";
  EXPECT_EQ(rig.dut.state(), DriverState::kTorqueOff);
  EXPECT_EQ(rig.dut.health(Clock::now()).code, health_code::kStaleTorqueOff);
  for (std::size_t m = 0; m < 4; ++m) EXPECT_FALSE(rig.dut.status().torque_enabled[m]);
}

TEST(HandDriver, EveryInjectedBusFaultIsDetectedCountedReportedAndSurvived) {
  Rig rig;
  Controller ctl;
  ctl.goals = {0.3, 0.3, 0.3, 0.1};
  rig.run(100ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  expect_no_new_bus_errors(rig, 0);

  struct Case {
    BusFault fault;
    std::uint8_t id;
    const char* report;
    std::uint64_t FaultCounters::*counter;
  };
  const Case cases[] = {
      {BusFault::kCorruptCrc, 2, "servo 2 (finger_3): CRC error", &FaultCounters::crc_errors},
      {BusFault::kDrop, 3, "servo 3 (finger_4): timeout", &FaultCounters::timeouts},
      {BusFault::kWrongId, 1, "wrong ID", &FaultCounters::wrong_ids},
      {BusFault::kTruncate, 4, "servo 4 (palm): truncated reply", &FaultCounters::truncated},
      {BusFault::kErrorByte, 2, "servo 2 (finger_3): status error (sync read: result fail)", &FaultCounters::status_errors},
      {BusFault::kLate, 4, "servo 4 (palm): timeout", &FaultCounters::timeouts},
      {BusFault::kGarbage, 1, "noise bytes", &FaultCounters::noise},
  };
  for (const Case& c : cases) {
    const std::uint64_t before = rig.dut.counters().*c.counter;
    const std::int64_t errors_before = rig.dut.status().bus_errors;
    rig.vbus.inject(c.id, c.fault, 1, 0.03);
    rig.run(60ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
    EXPECT_GT(rig.dut.counters().*c.counter, before) << c.report;
    EXPECT_GT(rig.dut.status().bus_errors, errors_before) << c.report;
    EXPECT_TRUE(rig.reports_contain(c.report)) << c.report;
    // Recovered: still following commands, nothing latched.
    EXPECT_EQ(rig.dut.state(), DriverState::kOk) << c.report;
  }
  EXPECT_EQ(rig.dut.health(Clock::now()).code, health_code::kBusFaults);
  // After the faults stop, cycles are clean again.
  const std::int64_t settled = rig.dut.status().bus_errors;
  rig.run(100ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  expect_no_new_bus_errors(rig, settled);
  for (std::size_t m = 0; m < 4; ++m) EXPECT_NEAR(rig.dut.status().present_position[m], ctl.goals[m], 0.01);
}

class Latch : public ::testing::TestWithParam<std::uint8_t> {};

TEST_P(Latch, HardwareErrorLatchesUntilTheTorqueEdgeReset) {
  const std::uint8_t bits = GetParam();
  Rig rig;
  Controller ctl;
  ctl.goals = {0.4, 0.4, 0.4, 0.1};
  rig.run(150ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  rig.vbus.raise_hardware_error(3, bits);
  rig.run(60ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  ASSERT_EQ(rig.dut.state(), DriverState::kFault);
  const HealthOut h = rig.dut.health(Clock::now());
  EXPECT_EQ(h.severity, 2);
  EXPECT_EQ(h.code, health_code::kHardwareError);
  EXPECT_NE(h.text.find("servo 3 (finger_4): hardware error " + dxl::describe_hardware_error(bits)), std::string::npos) << h.text;
  EXPECT_EQ(rig.dut.status().hardware_error[2], bits);
  EXPECT_FALSE(rig.dut.status().torque_enabled[2]);
  EXPECT_GE(rig.dut.counters().alerts, 1U);
  // Latched: new goals are not followed, and all-on commands alone do not reset.
  ctl.goals = {1.5, 1.5, 1.5, 0.5};
  rig.run(150ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  EXPECT_EQ(rig.dut.state(), DriverState::kFault);
  EXPECT_NEAR(rig.dut.status().present_position[0], 0.4, 0.01);
  // The reset: torque_enable false on all motors, then true on all.
  ctl.torque = false;
  rig.run(50ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  ctl.torque = true;
  rig.run(700ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  EXPECT_EQ(rig.dut.state(), DriverState::kOk) << (rig.reports_contain("reset") ? "" : "no reset report");
  EXPECT_TRUE(rig.reports_contain("reset complete"));
  EXPECT_EQ(rig.dut.status().hardware_error[2], 0);
  for (std::size_t m = 0; m < 4; ++m) {
    EXPECT_TRUE(rig.dut.status().torque_enabled[m]) << m;
    EXPECT_NEAR(rig.dut.status().present_position[m], ctl.goals[m], 0.02) << m;
  }
  EXPECT_EQ(rig.reg(3, x::kBusWatchdog), 5);  // RAM settings restored after the reboot
  EXPECT_EQ(rig.reg(3, x::kGoalCurrent), dxl::amps_to_current_raw(0.70));
}

INSTANTIATE_TEST_SUITE_P(OverloadAndOverheat, Latch,
                         ::testing::Values(dxl::hw_error::kOverload, dxl::hw_error::kOverheating));

TEST(HandDriver, ALostServoLatchesAFault) {
  Rig rig;
  Controller ctl;
  rig.run(50ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  rig.vbus.inject(4, BusFault::kDrop, 15);  // max_consecutive_errors = 10
  rig.run(200ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  EXPECT_EQ(rig.dut.state(), DriverState::kFault);
  EXPECT_EQ(rig.dut.health(Clock::now()).code, health_code::kServoLost);
  EXPECT_TRUE(rig.reports_contain("servo 4 (palm): no valid reply for 10 cycles"));
}

TEST(HandDriver, AStalledDriverFindsTheTrippedWatchdogAndRearms) {
  Rig rig;
  Controller ctl;
  ctl.goals = {0.2, 0.2, 0.2, 0.0};
  rig.run(100ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  std::this_thread::sleep_for(250ms);  // the process stalls: no bus traffic for > 100 ms
  bool tripped = false;
  rig.vbus.with_servo(1, [&](VirtualServo& s) { tripped = s.watchdog_tripped(); });
  EXPECT_TRUE(tripped);  // the servos stopped themselves
  ctl.goals = {0.8, 0.8, 0.8, 0.3};
  rig.run(400ms, [&](Clock::time_point now) { ctl(rig.dut, now); });
  EXPECT_TRUE(rig.reports_contain("bus cycle gap"));
  rig.vbus.with_servo(1, [&](VirtualServo& s) { tripped = s.watchdog_tripped(); });
  EXPECT_FALSE(tripped);
  EXPECT_EQ(rig.reg(1, x::kBusWatchdog), 5);
  for (std::size_t m = 0; m < 4; ++m) EXPECT_NEAR(rig.dut.status().present_position[m], ctl.goals[m], 0.02) << m;
}

TEST(HwConfig, JsonRoundTripAndClearErrors) {
  const HwDriverConfig def;
  const HwDriverConfig back = config_from_json(config_to_json(def));
  EXPECT_EQ(config_to_json(back), config_to_json(def));
  auto expect_error = [](nlohmann::json j, const std::string& needle) {
    try {
      config_from_json(j);
      ADD_FAILURE() << "no error for " << j.dump();
    } catch (const HwConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error({{"baud_rate", 1000000}}, "unknown key 'baud_rate'");
  expect_error({{"baud", 12345}}, "baud: 12345 not supported");
  expect_error({{"stale_policy", "panic"}}, "stale_policy");
  expect_error({{"rate_hz", "fast"}}, "rate_hz: wrong type");
  nlohmann::json dup = config_to_json(def);
  dup["motors"][1]["id"] = 1;
  expect_error(dup, "duplicate id 1");
  nlohmann::json range = config_to_json(def);
  range["motors"][0]["max_rad"] = -1.0;
  expect_error(range, "min_rad < max_rad");
  EXPECT_THROW(load_config("no/such/file.json"), HwConfigError);
  // The shipped reference file loads.
  EXPECT_NO_THROW(load_config(std::string(FG_HW_DRIVER_CONFIG_DIR) + "/model_q.json"));
}

}  // namespace
}  // namespace fg::hw_driver
