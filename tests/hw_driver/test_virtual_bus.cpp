// The virtual XM430 bus through a real serial file descriptor (pty): transactions, firmware rules,
// watchdog, reboot, and each injected fault as HandBus classifies it.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "fg/hw_driver/dxl/control_table.hpp"
#include "fg/hw_driver/dxl/status.hpp"
#include "fg/hw_driver/dxl/units.hpp"
#include "fg/hw_driver/hand_bus.hpp"
#include "fg/hw_driver/serial_port.hpp"
#include "fg/hw_driver/virtual_servo_bus.hpp"

namespace fg::hw_driver {
namespace {

namespace x = dxl::xm430;

struct Rig {
  explicit Rig(bool wire_time = true)
      : plant(std::make_shared<FirstOrderPlant>(4)),
        vbus(make_options(wire_time), plant),
        port(vbus.device_path(), 1000000),
        dut(port, 500e-6, 0.02) {}
  static VirtualBusOptions make_options(bool wire_time) {
    VirtualBusOptions o;
    o.emulate_wire_time = wire_time;
    return o;
  }
  std::shared_ptr<FirstOrderPlant> plant;
  VirtualServoBus vbus;
  SerialPort port;
  HandBus dut;
};

std::int64_t reg_of(VirtualServoBus& b, std::uint8_t id, const dxl::Register& r) {
  std::int64_t v = 0;
  b.with_servo(id, [&](VirtualServo& s) { v = s.reg(r); });
  return v;
}

TEST(VirtualBus, PingReadWriteThroughThePty) {
  Rig rig;
  for (std::uint8_t id = 1; id <= 4; ++id) {
    const Reply r = rig.dut.ping(id);
    ASSERT_TRUE(r.ok) << int(id);
    EXPECT_EQ(dxl::get_le(r.data.data(), 2), x::kModelNumberW350);
  }
  EXPECT_FALSE(rig.dut.ping(9).ok);  // nobody there
  EXPECT_EQ(rig.dut.counters().timeouts, 1U);
  EXPECT_TRUE(rig.dut.write(2, x::kOperatingMode, x::kModeCurrentBasedPosition).ok);
  const Reply r = rig.dut.read(2, x::kOperatingMode.address, 1);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.data[0], x::kModeCurrentBasedPosition);
  EXPECT_EQ(reg_of(rig.vbus, 2, x::kOperatingMode), 5);
}

TEST(VirtualBus, FirmwareRulesGiveStatusErrors) {
  Rig rig;
  ASSERT_TRUE(rig.dut.write(1, x::kTorqueEnable, 1).ok);
  // EEPROM is locked with torque on; read-only registers refuse writes.
  EXPECT_FALSE(rig.dut.write(1, x::kOperatingMode, 3).ok);
  EXPECT_FALSE(rig.dut.write(1, x::kPresentPosition, 0).ok);
  EXPECT_FALSE(rig.dut.write(1, x::kGoalCurrent, 5000).ok);  // above Current Limit
  EXPECT_EQ(rig.dut.counters().status_errors, 3U);
  const auto events = rig.dut.take_events();
  ASSERT_EQ(events.size(), 3U);
  EXPECT_EQ(events[0].kind, FaultKind::kStatusError);
  EXPECT_NE(events[0].detail.find("access error"), std::string::npos);
  EXPECT_NE(events[2].detail.find("data range error"), std::string::npos);
}

TEST(VirtualBus, SyncWriteMovesTheServosAndSyncReadSeesIt) {
  Rig rig;
  std::vector<std::pair<std::uint8_t, std::int64_t>> mode, on, goal, cur;
  for (std::uint8_t id = 1; id <= 4; ++id) {
    ASSERT_TRUE(rig.dut.write(id, x::kOperatingMode, x::kModeCurrentBasedPosition).ok);
    on.emplace_back(id, 1);
    goal.emplace_back(id, 200 * id);
    cur.emplace_back(id, 300);
  }
  ASSERT_TRUE(rig.dut.sync_write(x::kGoalCurrent, cur));
  ASSERT_TRUE(rig.dut.sync_write(x::kGoalPosition, goal));
  ASSERT_TRUE(rig.dut.sync_write(x::kTorqueEnable, on));
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  const auto replies = rig.dut.sync_read(kPresentBlockAddress, kPresentBlockLength, {1, 2, 3, 4});
  ASSERT_EQ(replies.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(replies[i].ok);
    PresentSample s;
    ASSERT_TRUE(decode_present_block(replies[i].data, s));
    EXPECT_NEAR(s.position_ticks, 200 * static_cast<int>(i + 1), 3);
  }
  EXPECT_EQ(rig.dut.counters().bus_errors(), 0U);
}

TEST(VirtualBus, EachInjectedFaultIsClassified) {
  Rig rig;
  const std::vector<std::uint8_t> ids = {1, 2, 3, 4};
  auto cycle = [&] { return rig.dut.sync_read(kPresentBlockAddress, kPresentBlockLength, ids); };
  ASSERT_EQ(rig.dut.counters().bus_errors(), 0U);

  rig.vbus.inject(2, BusFault::kCorruptCrc);
  auto r = cycle();
  EXPECT_FALSE(r[1].ok);
  EXPECT_TRUE(r[0].ok && r[2].ok && r[3].ok);
  EXPECT_EQ(rig.dut.counters().crc_errors, 1U);

  rig.vbus.inject(3, BusFault::kDrop);
  r = cycle();
  EXPECT_FALSE(r[2].ok);
  EXPECT_EQ(rig.dut.counters().timeouts, 1U);

  rig.vbus.inject(1, BusFault::kWrongId);
  r = cycle();
  EXPECT_FALSE(r[0].ok);
  EXPECT_EQ(rig.dut.counters().wrong_ids, 1U);

  rig.vbus.inject(4, BusFault::kTruncate);
  r = cycle();
  EXPECT_FALSE(r[3].ok);
  EXPECT_EQ(rig.dut.counters().truncated, 1U);

  rig.vbus.inject(2, BusFault::kErrorByte);
  r = cycle();
  EXPECT_FALSE(r[1].ok);
  EXPECT_EQ(rig.dut.counters().status_errors, 1U);

  rig.vbus.inject(1, BusFault::kGarbage);
  r = cycle();
  EXPECT_TRUE(r[0].ok);  // the reply behind the noise still gets through
  EXPECT_GE(rig.dut.counters().noise + rig.dut.counters().crc_errors + rig.dut.counters().malformed, 1U);

  // A late reply misses its transaction (timeout) and is found stale before the next one (noise).
  rig.vbus.inject(3, BusFault::kLate, 1, 0.05);
  r = cycle();
  EXPECT_FALSE(r[2].ok);
  EXPECT_EQ(rig.dut.counters().timeouts, 2U);
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  const auto noise_before = rig.dut.counters().noise;
  r = cycle();
  EXPECT_TRUE(r[0].ok && r[1].ok && r[2].ok && r[3].ok);
  EXPECT_EQ(rig.dut.counters().noise, noise_before + 1);

  rig.vbus.raise_hardware_error(4, dxl::hw_error::kOverload);
  r = cycle();
  EXPECT_TRUE(r[3].ok);
  EXPECT_TRUE(r[3].alert);
  EXPECT_EQ(rig.dut.counters().alerts, 1U);
  EXPECT_EQ(rig.vbus.stats().faults_applied, 7U);
  // Every fault produced an event naming the servo.
  const auto events = rig.dut.take_events();
  int named = 0;
  for (const auto& e : events) named += e.servo_id > 0;
  EXPECT_GE(named, 7);
}

TEST(VirtualBus, HostileBytesOnTheBusDoNotBreakTransactions) {
  Rig rig;
  std::mt19937_64 rng(3);
  for (int i = 0; i < 50; ++i) {
    std::vector<std::uint8_t> junk(1 + rng() % 40);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    if (i % 5 == 0) junk.insert(junk.begin(), {0xFF, 0xFF, 0xFD, 0x00, 0x02, 0xFF, 0x03});  // fake header, LEN 1023
    rig.vbus.send_raw(junk);
    rig.dut.sync_read(kPresentBlockAddress, kPresentBlockLength, {1, 2, 3, 4});
  }
  // After the noise stops, the bus works again.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  rig.dut.take_events();
  const auto r = rig.dut.sync_read(kPresentBlockAddress, kPresentBlockLength, {1, 2, 3, 4});
  rig.dut.take_events();
  const auto r2 = rig.dut.sync_read(kPresentBlockAddress, kPresentBlockLength, {1, 2, 3, 4});
  for (const auto& rep : r2) EXPECT_TRUE(rep.ok);
  EXPECT_GT(rig.dut.counters().bus_errors(), 0U);
  (void)r;
}

TEST(VirtualBus, WatchdogStopsAServoThatHearsNothing) {
  Rig rig;
  ASSERT_TRUE(rig.dut.write(1, x::kOperatingMode, x::kModeCurrentBasedPosition).ok);
  ASSERT_TRUE(rig.dut.write(1, x::kGoalCurrent, 300).ok);
  ASSERT_TRUE(rig.dut.write(1, x::kProfileVelocity, 20).ok);  // slow: ~0.48 rad/s
  ASSERT_TRUE(rig.dut.write(1, x::kBusWatchdog, 5).ok);       // 100 ms
  ASSERT_TRUE(rig.dut.write(1, x::kTorqueEnable, 1).ok);
  ASSERT_TRUE(rig.dut.write(1, x::kGoalPosition, 4000).ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // silence > watchdog
  bool tripped = false;
  rig.vbus.with_servo(1, [&](VirtualServo& s) { tripped = s.watchdog_tripped(); });
  EXPECT_TRUE(tripped);
  const Reply wd = rig.dut.read(1, x::kBusWatchdog.address, 1);
  ASSERT_TRUE(wd.ok);
  EXPECT_EQ(static_cast<std::int8_t>(wd.data[0]), -1);
  // Stopped short of the goal (about 0.1 s of motion), and goal writes are refused until cleared.
  const auto pos = reg_of(rig.vbus, 1, x::kPresentPosition);
  EXPECT_LT(pos, 200);
  EXPECT_FALSE(rig.dut.write(1, x::kGoalPosition, 3000).ok);
  ASSERT_TRUE(rig.dut.write(1, x::kBusWatchdog, 0).ok);
  EXPECT_TRUE(rig.dut.write(1, x::kGoalPosition, 3000).ok);
}

TEST(VirtualBus, OverloadShutsTheServoDownUntilReboot) {
  Rig rig;
  ASSERT_TRUE(rig.dut.write(3, x::kTorqueEnable, 1).ok);
  rig.vbus.raise_hardware_error(3, dxl::hw_error::kOverload);
  EXPECT_EQ(reg_of(rig.vbus, 3, x::kTorqueEnable), 0);  // Shutdown (63) has the overload bit by default
  const Reply r = rig.dut.write(3, x::kTorqueEnable, 1);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.alert);
  EXPECT_TRUE(rig.dut.reboot(3).ok);
  EXPECT_FALSE(rig.dut.probe(3).ok);  // still rebooting: no reply, and not a counted timeout
  const auto timeouts = rig.dut.counters().timeouts;
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  EXPECT_TRUE(rig.dut.probe(3).ok);
  EXPECT_EQ(rig.dut.counters().timeouts, timeouts);
  EXPECT_EQ(reg_of(rig.vbus, 3, x::kHardwareErrorStatus), 0);
  EXPECT_TRUE(rig.dut.write(3, x::kTorqueEnable, 1).ok);
}

TEST(VirtualBus, SerialPortRejectsBadDevices) {
  EXPECT_THROW(SerialPort("/nonexistent/ttyUSB9", 1000000), std::runtime_error);
  EXPECT_THROW(SerialPort("/dev/null", 1000000), std::runtime_error);  // not a terminal
  Rig rig;
  EXPECT_THROW(SerialPort(rig.vbus.device_path(), 12345), std::runtime_error);
}

}  // namespace
}  // namespace fg::hw_driver

namespace fg::hw_driver {
namespace {

// The glue a MuJoCo-backed bus uses: the servos' drives come out, the owner's motor states go in.
TEST(VirtualBus, MailboxPlantCarriesDrivesOutAndStatesIn) {
  auto plant = std::make_shared<MailboxPlant>(4);
  VirtualBusOptions o;
  VirtualServoBus vbus(o, plant);
  SerialPort port(vbus.device_path(), 1000000);
  HandBus dut(port, 0.0, 0.02);
  namespace x = dxl::xm430;
  ASSERT_TRUE(dut.write(2, x::kOperatingMode, x::kModeCurrentBasedPosition).ok);
  ASSERT_TRUE(dut.write(2, x::kGoalCurrent, 372).ok);  // 1.0 A
  ASSERT_TRUE(dut.write(2, x::kGoalPosition, 3000).ok);
  ASSERT_TRUE(dut.write(2, x::kTorqueEnable, 1).ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const MotorDrive d = plant->drives()[1];
  EXPECT_TRUE(d.torque_enabled);
  EXPECT_NEAR(d.goal_position_rad, dxl::ticks_to_rad(3000), 1e-9);
  EXPECT_NEAR(d.goal_current_a, 372 * 2.69e-3, 1e-9);
  // The owner publishes what MuJoCo did; the bus reports it as Present Position.
  std::vector<MotorState> states(4);
  states[1].position_rad = dxl::ticks_to_rad(2500);
  states[1].current_a = 0.5;
  plant->publish(states);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto r = dut.sync_read(kPresentBlockAddress, kPresentBlockLength, {2});
  ASSERT_TRUE(r[0].ok);
  PresentSample s;
  ASSERT_TRUE(decode_present_block(r[0].data, s));
  EXPECT_EQ(s.position_ticks, 2500);
  EXPECT_EQ(s.current_raw, dxl::amps_to_current_raw(0.5));
}

}  // namespace
}  // namespace fg::hw_driver
