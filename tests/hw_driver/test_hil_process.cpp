// Hardware-in-the-loop without hardware: sim_driver --servo-bus pty presents the MuJoCo hand's four motors
// as XM430 servos on a pseudo-terminal, hw_driver drives them through Protocol 2.0, and this test is the
// controller on a private LCM UDP bus (ttl=0). A scripted pinch of the cube (sim_driver's grasp helper)
// sent as HAND_COMMAND must take the cube off its stand and hold it, and HAND_STATUS (from hw_driver alone)
// must show what only the simulation produces: the rotary pair stalled on the cube at its current limit,
// and the palm turning the held cube by what it reports.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/sim/grasp.hpp"
#include "fglcm/hand_command_t.hpp"
#include "fglcm/hand_status_t.hpp"
#include "fglcm/health_t.hpp"
#include "fglcm/sim_truth_t.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using fglcm::hand_status_t;
using fglcm::health_t;

std::string private_udpm_url() {
  const int port = 20000 + static_cast<int>(getpid() % 20000);
  return "udpm://239.255.76.81:" + std::to_string(port) + "?ttl=0";
}

// A child process with stdout and stderr in `log`.
class Child {
 public:
  Child(std::vector<std::string> args, const std::string& log) : log_(log) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    ok_ = posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ) == 0;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool ok() const { return ok_; }
  bool running() {
    if (reaped_) return false;
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) == pid_) {
      reaped_ = true;
      status_ = st;
      return false;
    }
    return true;
  }
  // SIGINT, then the exit code (-1 if it did not exit by itself within 5 s).
  int interrupt() {
    if (!running()) return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
    kill(pid_, SIGINT);
    const auto end = Clock::now() + 5s;
    while (Clock::now() < end) {
      if (!running()) return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }
  std::string log() const {
    std::ifstream in(log_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

 private:
  std::string log_;
  pid_t pid_ = 0;
  bool ok_ = false;
  bool reaped_ = false;
  int status_ = 0;
};

fglcm::hand_command_t command_from(const fg::sim::HandGoals& g, int64_t seq) {
  fglcm::hand_command_t c{};
  c.utime = fg::wall_utime();
  c.seq = seq;
  for (int i = 0; i < fg::sim::kNumMotors; ++i) {
    c.goal_position[i] = g[i].position;
    c.torque_enable[i] = g[i].torque_enable;
    c.current_limit[i] = g[i].current_limit;
    c.profile_velocity[i] = g[i].profile_velocity;
  }
  return c;
}

// Rotation of b relative to a about the hand's z axis, rad.
double yaw_between(const double a[4], const double b[4]) {
  // q = b * conj(a); its z part over its w part is tan(yaw / 2) for a rotation about z.
  const double w = b[0] * a[0] + b[1] * a[1] + b[2] * a[2] + b[3] * a[3];
  const double z = -b[0] * a[3] + b[3] * a[0] - b[1] * a[2] + b[2] * a[1];
  return 2.0 * std::atan2(z, w);
}

TEST(HilProcess, HwDriverHoldsAndTurnsTheSimulatedCubeThroughThePty) {
  std::string dir_template = (std::filesystem::temp_directory_path() / "fg_hil_XXXXXX").string();
  ASSERT_NE(mkdtemp(dir_template.data()), nullptr);
  const std::string dir = dir_template;
  const std::string link = dir + "/servo_bus";
  const std::string url = private_udpm_url();
  fg::Bus bus(url);
  fg::SafeSubscriber<hand_status_t> status(bus, fg::channels::kHandStatus);
  fg::SafeSubscriber<fglcm::sim_truth_t> truth(bus, fg::channels::kSimTruth);
  fg::SafeSubscriber<health_t> health(bus, fg::channels::kHealth);
  health_t sim_health{}, hw_health{};
  bool sim_health_seen = false, hw_health_seen = false;
  health.set_callback([&](const health_t& h) {
    if (h.process == health_t::PROC_SIM_DRIVER) sim_health = h, sim_health_seen = true;
    if (h.process == health_t::PROC_HW_DRIVER) hw_health = h, hw_health_seen = true;
  });
  auto wait_for = [&](const std::function<bool()>& pred, Clock::duration timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      bus.wait_until(Clock::now() + 5ms);
      if (pred()) return true;
    }
    return false;
  };

  // As root the processes run at launch.sh's SCHED_FIFO priorities, as deployed: without them a busy
  // machine (a compile beside the tests) starved the pty link for 100 ms and hw_driver declared a servo lost.
  const bool root = ::geteuid() == 0;
  std::vector<std::string> sim_args{SIM_DRIVER_BIN, "--lcm-url", url, "--object", "cube", "--clock", "real",
                                    "--pedestal_delay", "0.5", "--servo-bus", "pty", "--servo-link", link,
                                    "--servo-config", HIL_CONFIG};
  if (root) sim_args.insert(sim_args.end(), {"--rt_priority", "40"});
  Child sim(sim_args, dir + "/sim_driver.log");
  ASSERT_TRUE(sim.ok());
  struct stat st {};
  const auto link_deadline = Clock::now() + 20s;
  while (::lstat(link.c_str(), &st) != 0 && Clock::now() < link_deadline && sim.running()) std::this_thread::sleep_for(20ms);
  ASSERT_EQ(::lstat(link.c_str(), &st), 0) << "sim_driver made no servo link:\n" << sim.log();
  ASSERT_TRUE(wait_for([&] { return truth.accepted() > 5; }, 10s)) << "no SIM_TRUTH:\n" << sim.log();
  EXPECT_EQ(status.accepted(), 0) << "sim_driver must not publish HAND_STATUS behind the servo bus";

  std::vector<std::string> hw_args{HW_DRIVER_BIN, "--lcm-url", url, "--port", link, "--config", HIL_CONFIG,
                                   "--stats-period", "0"};
  if (root) hw_args.insert(hw_args.end(), {"--rt-priority", "20"});
  Child hw(hw_args, dir + "/hw_driver.log");
  ASSERT_TRUE(hw.ok());
  ASSERT_TRUE(wait_for([&] { return status.accepted() > 20; }, 10s)) << "no HAND_STATUS:\n" << hw.log();
  EXPECT_EQ(status.latest().driver_state, hand_status_t::DRIVER_STARTING);
  // Before any command: the limp simulated hand at rest, seen through the servos' offsets and directions.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(status.latest().present_position[i], 0.0, 0.02) << i;
  const fglcm::sim_truth_t before = truth.latest();

  // A 60 Hz controller: the canonical pinch for 3.5 s (stand lowered from 0.5 s), then the palm to 0.3 rad.
  const fg::sim::ScriptedGrasp script(fg::sim::grasp_params("cube"), fg::sim::HoldPair::kRotaryPair);
  const double palm_goal = 0.3;
  int64_t seq = 0;
  fglcm::sim_truth_t held{};
  hand_status_t held_status{};
  const auto start = Clock::now();
  const int64_t count0 = status.accepted();
  auto next = start;
  bool took_held = false;
  while (Clock::now() - start < 5s) {
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    if (Clock::now() >= next) {
      fg::sim::HandGoals g = script.goals_at(t);
      if (t >= script.settled_time()) {
        if (!took_held) {
          held = truth.latest();
          held_status = status.latest();
          took_held = true;
        }
        g[fg::sim::kMotorPalm].position = palm_goal;
      }
      bus.publish(fg::channels::kHandCommand, command_from(g, ++seq));
      next += 16667us;
    }
    bus.wait_until(std::min(next, Clock::now() + 5ms));
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const hand_status_t s = status.latest();
  const fglcm::sim_truth_t end = truth.latest();
  const std::string logs = "\n--- sim_driver ---\n" + sim.log() + "\n--- hw_driver ---\n" + hw.log();

  const double yaw = yaw_between(held.object_orientation, end.object_orientation);
  std::printf("hil: status %.1f Hz, pinch %.3f rad at %.3f A, fingers 3/4 %.3f/%.3f rad, cube dz %.1f mm, "
              "palm %.3f rad, cube yaw %.3f rad, bus errors %lld\n",
              static_cast<double>(status.accepted() - count0) / seconds,
              held_status.present_position[fg::sim::kMotorRotaryPair], held_status.present_current[fg::sim::kMotorRotaryPair],
              held_status.present_position[fg::sim::kMotorFinger3], held_status.present_position[fg::sim::kMotorFinger4],
              (end.object_position[2] - before.object_position[2]) * 1e3, s.present_position[fg::sim::kMotorPalm], yaw,
              static_cast<long long>(s.bus_errors));
  // HAND_STATUS comes from hw_driver alone (one 200 Hz stream), with commands followed.
  const double rate = static_cast<double>(status.accepted() - count0) / seconds;
  // A floor, not a benchmark: parallel tests on 2 cores can take a share of the cycles (hw_driver_bench
  // measures the sustained rate).
  EXPECT_GT(rate, 100.0) << logs;
  EXPECT_LT(rate, 230.0) << logs;
  EXPECT_EQ(s.driver_state, hand_status_t::DRIVER_OK) << logs;
  EXPECT_GE(s.last_command_seq, seq - 3);
  ASSERT_TRUE(took_held);
  // The pinch: the rotary pair stopped on the cube well short of its 1.2 rad goal, at its current limit.
  const double pinch_current = fg::sim::grasp_params("cube").rotary_current;
  EXPECT_GT(held_status.present_position[fg::sim::kMotorRotaryPair], 0.2) << logs;
  EXPECT_LT(held_status.present_position[fg::sim::kMotorRotaryPair], 1.1) << logs;
  EXPECT_NEAR(held_status.present_current[fg::sim::kMotorRotaryPair], pinch_current, 0.06) << logs;
  EXPECT_NEAR(held_status.present_position[fg::sim::kMotorFinger3], -0.3, 0.03);
  EXPECT_NEAR(held_status.present_position[fg::sim::kMotorFinger4], -0.3, 0.03);
  // The cube is off its lowered stand and held (truth), where it was picked up.
  EXPECT_FALSE(end.object_dropped) << logs;
  EXPECT_NEAR(held.object_position[2], before.object_position[2], 0.01);
  EXPECT_NEAR(end.object_position[2], before.object_position[2], 0.01);
  // The palm turned to its goal (status) and the held cube turned with it (truth).
  EXPECT_NEAR(s.present_position[fg::sim::kMotorPalm], palm_goal, 0.02) << logs;
  EXPECT_NEAR(yaw, s.present_position[fg::sim::kMotorPalm], 0.06) << logs;

  ASSERT_TRUE(sim_health_seen && hw_health_seen);
  // No fault on either side (a busy machine may cost a late reply or a slow second: warnings).
  EXPECT_LT(sim_health.severity, health_t::SEV_FAULT) << sim_health.text;
  EXPECT_LT(hw_health.severity, health_t::SEV_FAULT) << hw_health.text;

  // Clean stops: hw_driver first (torque off on every servo), then the simulator, which removes its link.
  EXPECT_EQ(hw.interrupt(), 0) << logs;
  EXPECT_EQ(sim.interrupt(), 0) << logs;
  EXPECT_NE(::lstat(link.c_str(), &st), 0) << "the servo link outlived sim_driver";
  const std::string sim_log = sim.log();
  EXPECT_NE(sim_log.find("servo bus instructions="), std::string::npos) << sim_log;
  EXPECT_NE(sim_log.find("crc_errors=0"), std::string::npos) << sim_log;
  ::unlink((dir + "/sim_driver.log").c_str());
  ::unlink((dir + "/hw_driver.log").c_str());
  ::rmdir(dir.c_str());
}

TEST(HilProcess, ServoBusModeRefusesLockstepAndStrayFlags) {
  const std::string bin = SIM_DRIVER_BIN;
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " --servo-bus pty --clock sim >/dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " --servo-link ./x >/dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((bin + " --servo-bus serial >/dev/null 2>&1").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system(
                (bin + " --servo-bus pty --servo-config /nonexistent.json --lcm-url memq:// >/dev/null 2>&1").c_str())),
            2);
}

}  // namespace
