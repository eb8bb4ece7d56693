// sim_driver behind a servo link (--servo-bus pty): the frame conversions between the simulated motors and
// the virtual XM430s, the agreement of hw_driver's configurations with the simulated motors' ranges, the
// DriverNode with a link (no HAND_COMMAND, no HAND_STATUS, goals from the link, readings to it), and the
// whole protocol path in-process: hw_driver's HandDriver on the link's pty drives the MuJoCo hand.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/hw_driver/config.hpp"
#include "fg/hw_driver/driver_core.hpp"
#include "fg/hw_driver/dxl/control_table.hpp"
#include "fg/hw_driver/dxl/units.hpp"
#include "fg/hw_driver/hand_bus.hpp"
#include "fg/hw_driver/serial_port.hpp"
#include "fg/sim/driver_node.hpp"
#include "fg/sim/servo_link.hpp"
#include "fglcm/hand_command_t.hpp"
#include "fglcm/hand_status_t.hpp"
#include "fglcm/health_t.hpp"
#include "fglcm/sim_truth_t.hpp"

namespace fg::sim {
namespace {

namespace x = hw_driver::dxl::xm430;

const std::string kSimConfig = std::string(FG_HW_DRIVER_CONFIG_DIR) + "/model_q_sim.json";
const std::string kRigConfig = std::string(FG_HW_DRIVER_CONFIG_DIR) + "/model_q.json";

std::unique_ptr<HandSim> make_sim() {
  SimConfig c;
  c.object = "cube";
  c.models_dir = FG_SIM_TEST_MODELS_DIR;
  return std::make_unique<HandSim>(c);
}

TEST(ServoLink, GoalsAndReadingsRoundTripThroughHwDriversTickConversion) {
  // hw_driver: goal ticks = offset + direction * round(rad / lsb); present rad = direction * (ticks - offset) * lsb.
  const MotorRange range = MotorLimits{}.motor[kMotorFinger4];
  for (const ServoMount mount : {ServoMount{3, 2731, -1}, ServoMount{1, 1650, 1}, ServoMount{4, 2048, 1}}) {
    for (double rad : {-0.3, 0.0, 0.4, 1.37, 2.3}) {
      const auto ticks = mount.offset_ticks + mount.direction * static_cast<int32_t>(std::lround(rad / x::kRadPerTick));
      hw_driver::MotorDrive d;
      d.torque_enabled = true;
      d.goal_position_rad = hw_driver::dxl::ticks_to_rad(ticks);  // what the virtual servo hands its plant
      d.goal_current_a = 0.5;
      d.profile_velocity_rad_s = 2.0;
      const ServoGoal g = goal_from_drive(d, mount, range);
      EXPECT_NEAR(g.position, rad, x::kRadPerTick / 2 + 1e-12) << mount.offset_ticks << " " << rad;
      EXPECT_TRUE(g.torque_enable);
      EXPECT_DOUBLE_EQ(g.current_limit, 0.5);
      EXPECT_DOUBLE_EQ(g.profile_velocity, 2.0);

      ServoReading r;
      r.position = std::round(rad / x::kRadPerTick) * x::kRadPerTick;  // HandSim quantises to counts
      r.velocity = -12 * x::kRadPerSecPerVelocityUnit;
      r.current = 100 * x::kAmpsPerCurrentUnit;
      const hw_driver::MotorState s = state_from_reading(r, mount);
      const int32_t present = hw_driver::dxl::rad_to_ticks(s.position_rad);
      EXPECT_EQ(present, ticks);
      EXPECT_NEAR(mount.direction * hw_driver::dxl::ticks_to_rad(present - mount.offset_ticks), r.position, 1e-12);
      EXPECT_EQ(hw_driver::dxl::rad_s_to_velocity_raw(s.velocity_rad_s), -12 * mount.direction);
      EXPECT_EQ(hw_driver::dxl::amps_to_current_raw(s.current_a), 100 * mount.direction);
    }
  }
}

TEST(ServoLink, ZeroCurrentAndUnlimitedSpeedMapToWhatTheSimulatedServoTakes) {
  const MotorRange range = MotorLimits{}.motor[kMotorRotaryPair];
  hw_driver::MotorDrive d;
  d.goal_current_a = 0.0;          // a real XM430 is limp at Goal Current 0
  d.profile_velocity_rad_s = 0.0;  // Profile Velocity 0 = no limit
  const ServoGoal g = goal_from_drive(d, ServoMount{}, range);
  EXPECT_GT(g.current_limit, 0.0);
  EXPECT_LE(g.current_limit, x::kAmpsPerCurrentUnit);
  EXPECT_DOUBLE_EQ(g.profile_velocity, range.max_speed);
  EXPECT_FALSE(g.torque_enable);
  d.goal_current_a = 10.0;
  d.profile_velocity_rad_s = 50.0;
  const ServoGoal capped = goal_from_drive(d, ServoMount{}, range);
  EXPECT_DOUBLE_EQ(capped.current_limit, range.max_current);
  EXPECT_DOUBLE_EQ(capped.profile_velocity, range.max_speed);
}

TEST(ServoLink, HwDriverConfigurationsAgreeWithTheSimulatedMotors) {
  for (const std::string& path : {kSimConfig, kRigConfig}) {
    const hw_driver::HwDriverConfig c = hw_driver::load_config(path);
    for (const auto& d : config_disagreements(c, MotorLimits{})) ADD_FAILURE() << path << ": " << d;
  }
  EXPECT_TRUE(config_disagreements(hw_driver::HwDriverConfig{}, MotorLimits{}).empty());
  hw_driver::HwDriverConfig off = hw_driver::load_config(kSimConfig);
  off.motors[3].max_rad = 1.2;
  off.motors[1].default_current_a = 0.5;
  const auto d = config_disagreements(off, MotorLimits{});
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NE(d[0].find("finger"), std::string::npos) << d[0];
  EXPECT_NE(d[1].find("palm"), std::string::npos) << d[1];
  // The simulated-rig file mounts its servos differently from the factory centre (so a mismatch shows).
  const ServoMounts m = mounts_from_config(hw_driver::load_config(kSimConfig));
  EXPECT_EQ(m[kMotorFinger4].direction, -1);
  EXPECT_NE(m[kMotorRotaryPair].offset_ticks, 2048);
}

// A link standing in for the servo bus.
class FakeLink : public MotorLink {
 public:
  HandGoals goals() override { return goals_now; }
  void report(const std::array<ServoReading, kNumMotors>& r) override {
    last = r;
    ++reports;
  }
  int64_t traffic() const override { return traffic_count; }
  HandGoals goals_now{};
  std::array<ServoReading, kNumMotors> last{};
  int reports = 0;
  int64_t traffic_count = 0;
};

TEST(ServoLink, NodeBehindALinkTakesNoCommandPublishesNoStatusButTruthAndHealth) {
  Bus bus("memq://");
  auto sim = make_sim();
  FakeLink link;
  for (auto& g : link.goals_now) g.torque_enable = false;
  SafeSubscriber<fglcm::hand_status_t> status(bus, channels::kHandStatus);
  SafeSubscriber<fglcm::sim_truth_t> truth(bus, channels::kSimTruth);
  SafeSubscriber<fglcm::health_t> health(bus, channels::kHealth);
  DriverOptions o;
  o.pedestal_retract_delay_s = 5.0;  // scheduled at the first torque-on; the cube stays on it here
  DriverNode node(bus, *sim, o, &link);
  EXPECT_FALSE(sim->goals()[0].torque_enable) << "behind a link the servos start as the link says";

  // A HAND_COMMAND on the bus is not this node's business.
  fglcm::hand_command_t cmd{};
  cmd.seq = 1;
  for (int i = 0; i < kNumMotors; ++i) {
    cmd.torque_enable[i] = true;
    cmd.goal_position[i] = 1.0;
  }
  bus.publish(channels::kHandCommand, cmd);
  int64_t t = 0;
  auto run = [&](double seconds) {
    const int64_t end = t + static_cast<int64_t>(seconds * 1e6);
    while (t < end) {
      bus.poll();
      t += 5000;
      node.advance_to(t);
      node.tick(t);
      link.traffic_count += 1;
    }
  };
  run(0.3);
  EXPECT_EQ(node.commands_accepted(), 0);
  EXPECT_FALSE(sim->goals()[kMotorFinger3].torque_enable);
  EXPECT_FALSE(sim->pedestal_retraction_scheduled()) << "no torque yet: the stand stays";

  // The link turns torque on and moves finger 3: the simulation follows, readings go back to the link.
  link.goals_now[kMotorFinger3] = ServoGoal{0.4, 0.7, 3.0, true};  // short of the cube on its stand
  run(0.6);
  bus.poll();
  EXPECT_TRUE(sim->pedestal_retraction_scheduled());
  EXPECT_NEAR(link.last[kMotorFinger3].position, 0.4, 0.06);
  EXPECT_TRUE(link.last[kMotorFinger3].torque_enabled);
  EXPECT_GE(link.reports, 180);
  EXPECT_EQ(status.accepted(), 0) << "HAND_STATUS is hw_driver's";
  EXPECT_GE(truth.accepted(), 170);
  EXPECT_EQ(truth.latest().utime, t) << "SIM_TRUTH is stamped with the stack time given to tick()";
  ASSERT_TRUE(health.has_message());
  EXPECT_EQ(health.latest().code, kHealthOk);

  // The driver goes quiet: HEALTH warns (the servos' own watchdog stops them).
  const int64_t quiet = link.traffic_count;
  const int64_t end = t + 400000;
  while (t < end) {
    bus.poll();
    t += 5000;
    node.advance_to(t);
    node.tick(t);
  }
  EXPECT_EQ(link.traffic_count, quiet);
  EXPECT_EQ(health.latest().code, kHealthNoCommand);
  EXPECT_EQ(health.latest().severity, fglcm::health_t::SEV_WARN);
}

// hw_driver's own driver core on the link's pty, in-process, with the simulated-rig configuration
// (offsets and a mirrored servo): what it reports is exactly what the simulated servos read, and its
// goals move the simulated motors.
TEST(ServoLink, HwDriverCoreDrivesTheSimulatedHandThroughThePty) {
  Bus bus("memq://");
  auto sim = make_sim();
  hw_driver::HwDriverConfig cfg = hw_driver::load_config(kSimConfig);
  // This test checks what goes through the pty, not timing: the bus thread answering it shares 2 cores
  // with parallel tests and physics flat out on this thread, so a reply may come tens of ms late. A wide
  // reply margin keeps such a stall from turning into timeouts and the late-reply noise that follows
  // them (the deployed margin, 2 ms, is exercised by hw_driver_bench and the HIL process test).
  cfg.reply_timeout_margin_s = 0.05;
  PtyServoLinkOptions po;
  po.mounts = mounts_from_config(cfg);
  po.baud = cfg.baud;
  PtyServoLink link(po, *sim);
  DriverOptions o;
  DriverNode node(bus, *sim, o, &link);

  hw_driver::SerialPort port(link.device_path(), cfg.baud);
  hw_driver::HandBus hand_bus(port, cfg.return_delay_us * 1e-6, cfg.reply_timeout_margin_s);
  hw_driver::HandDriver driver(hand_bus, cfg);
  driver.start(hw_driver::Clock::now());

  hw_driver::CommandIn cmd;
  // Free motions that stop short of the cube on its stand; finger 4's servo is mirrored.
  const std::array<double, 4> goals{0.25, 0.45, 0.35, 0.3};
  cmd.goal_position = goals;
  cmd.torque_enable = {true, true, true, true};
  // A cycle every 5 ms of simulated time (physics runs as fast as it can; the servos keep wall time).
  int64_t t = node.sim_utime();
  hw_driver::StatusOut s;
  for (int k = 0; k < 300; ++k) {
    const auto now = hw_driver::Clock::now();
    ++cmd.seq;
    ASSERT_TRUE(driver.on_command(cmd, now));
    s = driver.cycle(now);
    t += 5000;
    node.advance_to(t);
    node.tick(t);
  }
  EXPECT_EQ(s.state, hw_driver::DriverState::kOk);
  std::string reports;
  for (const auto& r : driver.take_reports()) reports += r + "\n";
  // A stall longer than the margin is a counted timeout (plus the late reply it leaves as noise), not a
  // failure; corrupt, misaddressed or malformed packets are, and so are errors in more than 10 % of cycles.
  const auto& fc = driver.counters();
  EXPECT_LE(s.bus_errors, 30) << reports;
  EXPECT_EQ(fc.crc_errors, 0u) << reports;
  EXPECT_EQ(fc.wrong_ids, 0u) << reports;
  EXPECT_EQ(fc.malformed, 0u) << reports;
  EXPECT_EQ(fc.status_errors, 0u) << reports;
  const auto r = sim->read_servos();
  for (int i = 0; i < kNumMotors; ++i) {
    EXPECT_TRUE(s.torque_enabled[i]) << i;
    EXPECT_TRUE(r[i].torque_enabled) << i;
    // The simulated motor reached its goal, less the position loop's droop under the finger's return
    // spring (finger 4's servo is mirrored: its ticks go down).
    EXPECT_NEAR(r[i].position, goals[i], 0.06) << i;
    // The status is the simulated reading of at most one cycle ago.
    EXPECT_NEAR(s.present_position[i], r[i].position, 0.01) << i;
  }
  EXPECT_LT(driver.goal_ticks(kMotorFinger4), cfg.motors[kMotorFinger4].slack_offset_ticks);
  EXPECT_GT(link.stats().instructions, 600u);
}

}  // namespace
}  // namespace fg::sim
