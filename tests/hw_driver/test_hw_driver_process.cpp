// The hw_driver process end to end, as the stack sees it: a virtual servo bus on a pty, hw_driver started
// on it with --port, HAND_COMMAND published and HAND_STATUS / HEALTH received over a private LCM UDP bus.
// Checks the contract sim_driver also keeps (200 Hz status, seq, last_command_seq, tracking, states),
// hostile datagrams on HAND_COMMAND counted as rejects, and a clean SIGINT exit with torque off.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/hw_driver/dxl/control_table.hpp"
#include "fg/hw_driver/dxl/units.hpp"
#include "fg/hw_driver/virtual_servo_bus.hpp"
#include "fglcm/hand_command_t.hpp"
#include "fglcm/hand_status_t.hpp"
#include "fglcm/health_t.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::string private_udpm_url() {
  const int port = 40000 + static_cast<int>(getpid() % 20000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

TEST(HwDriverProcess, SpeaksTheHandContractOverLcmThroughThePty) {
  auto plant = std::make_shared<fg::hw_driver::FirstOrderPlant>(4);
  for (std::size_t m = 0; m < 4; ++m) plant->set_position(m, fg::hw_driver::dxl::ticks_to_rad(2048));
  // As root, the driver and the virtual bus thread run at SCHED_FIFO as deployed (launch.sh): a compile
  // beside the tests otherwise delays the pty link by tens of ms.
  const bool root = ::geteuid() == 0;
  fg::hw_driver::VirtualBusOptions vo;
  if (root) vo.rt_priority = 20;
  fg::hw_driver::VirtualServoBus vbus(vo, plant);
  const std::string url = private_udpm_url();
  fg::Bus bus(url);
  fg::SafeSubscriber<fglcm::hand_status_t> status(bus, fg::channels::kHandStatus);
  fg::SafeSubscriber<fglcm::health_t> health(bus, fg::channels::kHealth);

  std::vector<std::string> args = {HW_DRIVER_BIN, "--lcm-url", url, "--port", vbus.device_path(), "--stats-period", "0"};
  if (root) args.insert(args.end(), {"--rt-priority", "20"});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, HW_DRIVER_BIN, nullptr, nullptr, argv.data(), environ), 0);

  // Starting: status flows before any command, torque off.
  auto wait_for = [&](const std::function<bool()>& pred, Clock::duration timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      bus.wait_until(Clock::now() + 5ms);
      if (pred()) return true;
    }
    return false;
  };
  ASSERT_TRUE(wait_for([&] { return status.accepted() > 10; }, 5s)) << "no HAND_STATUS from hw_driver";
  EXPECT_EQ(status.latest().driver_state, fglcm::hand_status_t::DRIVER_STARTING);
  EXPECT_EQ(status.latest().last_command_seq, -1);

  // Hostile datagrams on HAND_COMMAND.
  const std::vector<uint8_t> junk = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  bus.publish_raw(fg::channels::kHandCommand, junk.data(), static_cast<unsigned>(junk.size()));

  // A 60 Hz controller.
  fglcm::hand_command_t cmd{};
  const double goals[4] = {0.8, 1.2, 0.4, -0.3};
  for (int i = 0; i < 4; ++i) {
    cmd.goal_position[i] = goals[i];
    cmd.torque_enable[i] = true;
  }
  const auto start = Clock::now();
  const std::int64_t seq0 = status.latest().seq;
  const std::int64_t count0 = status.accepted();
  auto next_cmd = start;
  while (Clock::now() - start < 1500ms) {
    if (Clock::now() >= next_cmd) {
      ++cmd.seq;
      cmd.utime = fg::wall_utime();
      bus.publish(fg::channels::kHandCommand, cmd);
      next_cmd += 16667us;
    }
    bus.wait_until(std::min(next_cmd, Clock::now() + 5ms));
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const fglcm::hand_status_t s = status.latest();
  const double rate = static_cast<double>(status.accepted() - count0) / seconds;
  // A servo-bus stream, well above the controller's 60 Hz. How close it holds 200 Hz is a figure of
  // hw_driver_bench, not of this test: parallel tests on 2 cores can take 10-20 % of the cycles.
  EXPECT_GT(rate, 100.0) << "HAND_STATUS rate";
  EXPECT_GT(s.bus_rate_hz, 100.0);
  EXPECT_LT(rate, 230.0) << "HAND_STATUS rate";
  EXPECT_EQ(s.seq - seq0, status.accepted() - count0) << "status seq must increase by one per message";
  EXPECT_EQ(s.driver_state, fglcm::hand_status_t::DRIVER_OK);
  EXPECT_GE(s.last_command_seq, cmd.seq - 2);
  EXPECT_GE(s.commands_rejected, 1);  // the junk datagram
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.present_position[i], goals[i], 0.02) << i;
    EXPECT_TRUE(s.torque_enabled[i]) << i;
  }
  EXPECT_TRUE(health.has_message());
  EXPECT_EQ(health.latest().process, fglcm::health_t::PROC_HW_DRIVER);

  // Commands stop: the driver holds within its 100 ms timeout.
  const auto stop = Clock::now();
  ASSERT_TRUE(wait_for([&] { return status.latest().driver_state == fglcm::hand_status_t::DRIVER_STALE_HOLD; }, 1s));
  EXPECT_LT(Clock::now() - stop, 200ms);

  // SIGINT: clean exit 0, torque off on every servo.
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFEXITED(wstatus));
  EXPECT_EQ(WEXITSTATUS(wstatus), 0);
  for (std::uint8_t id = 1; id <= 4; ++id) {
    vbus.with_servo(id, [](fg::hw_driver::VirtualServo& sv) { EXPECT_EQ(sv.reg(fg::hw_driver::dxl::xm430::kTorqueEnable), 0); });
  }
}

TEST(HwDriverProcess, ExitsWithCodeThreeAndAClearReasonWithoutServos) {
  const std::string url = private_udpm_url();
  const std::string bin = HW_DRIVER_BIN;
  const std::string cmd = bin + " --lcm-url '" + url + "' --port /nonexistent/ttyUSB7 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int rc = pclose(p);
  EXPECT_EQ(WEXITSTATUS(rc), 3) << out;
  EXPECT_NE(out.find("/nonexistent/ttyUSB7"), std::string::npos) << out;
}

TEST(HwDriverProcess, BadFlagsAndConfigExitTwo) {
  const std::string bin = HW_DRIVER_BIN;
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " --stale-policy panic >/dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " --config /nonexistent.json >/dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " --ids 1,2,3 >/dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " --clock sim >/dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " --help >/dev/null 2>&1").c_str())), 0);
}

}  // namespace
