// Pure units of sim_driver: the XM430 servo model, the command filter and the bus watchdog.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fg/sim/motor_command.hpp"
#include "fg/sim/servo.hpp"
#include "fg/sim/watchdog.hpp"

namespace fg::sim {
namespace {

constexpr double kDt = 0.001;

ServoGoal goal(double pos, double current = 1.0, double speed = 3.0, bool enable = true) {
  ServoGoal g;
  g.position = pos;
  g.current_limit = current;
  g.profile_velocity = speed;
  g.torque_enable = enable;
  return g;
}

TEST(Xm430Servo, DirectDriveReachesGoalAtProfileSpeed) {
  Xm430Servo dut;
  dut.set_goal(goal(0.5, 1.5, 1.0));
  // A light load joint integrated here (I = 0.004 kg m^2, like the palm armature).
  double q = 0.0, v = 0.0;
  double max_speed = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double tau = dut.direct_torque(kDt, q, v);
    v += kDt * tau / 0.004;
    q += kDt * v;
    max_speed = std::max(max_speed, std::abs(v));
  }
  EXPECT_NEAR(q, 0.5, 0.01);
  EXPECT_LT(max_speed, 1.25);  // profile velocity 1 rad/s, small overshoot of the tracking loop
  EXPECT_GT(max_speed, 0.8);
  EXPECT_NEAR(dut.read().position, 0.5, 0.01);
}

TEST(Xm430Servo, CurrentLimitCapsTorqueAgainstAStall) {
  Xm430Servo dut;
  dut.set_goal(goal(2.0, 0.5));  // far beyond a blocked load
  for (int i = 0; i < 3000; ++i) dut.step_spool(kDt, 0.2, 0.0);  // finger blocked at 0.2 rad of spool
  const double kt = dut.params().torque_constant;
  EXPECT_NEAR(dut.motor_torque(), 0.5 * kt, 1e-6);
  EXPECT_NEAR(dut.read().current, 0.5, 0.003);
  EXPECT_NEAR(dut.tendon_torque(), 0.5 * kt, 0.03);  // the tendon carries it (gearbox drag aside)
  EXPECT_GT(dut.angle(), 0.2);                          // the spool wound in: stretched tendon
  EXPECT_LT(dut.angle(), 0.3);
}

TEST(Xm430Servo, TendonOnlyPulls) {
  Xm430Servo dut;
  dut.set_goal(goal(-0.3, 1.0));
  for (int i = 0; i < 2000; ++i) {
    const double tension = dut.step_spool(kDt, 0.0, 0.0);
    ASSERT_GE(tension, 0.0);
  }
  EXPECT_NEAR(dut.angle(), -0.3, 0.01);  // the spool unwound: the tendon is slack
  EXPECT_EQ(dut.tendon_torque(), 0.0);
}

TEST(Xm430Servo, TorqueOffIsLimpAndReEnableDoesNotJump) {
  Xm430Servo dut;
  dut.set_goal(goal(1.0, 1.0, 3.0, false));
  for (int i = 0; i < 500; ++i) dut.step_spool(kDt, 0.0, 0.0);
  EXPECT_EQ(dut.motor_torque(), 0.0);
  EXPECT_FALSE(dut.read().torque_enabled);
  EXPECT_NEAR(dut.angle(), 0.0, 1e-9);
  dut.set_goal(goal(1.0, 1.0, 3.0, true));
  dut.step_spool(kDt, 0.0, 0.0);
  EXPECT_NEAR(dut.reference(), 0.003, 1e-6);  // the profile starts from the shaft, at 3 rad/s
}

TEST(Xm430Servo, ReadingsAreQuantisedLikeTheRegisters) {
  Xm430Servo dut;
  dut.reset(0.1234567);
  const ServoReading r = dut.read();
  const double lsb = dut.params().position_lsb;
  EXPECT_NEAR(std::fmod(r.position / lsb, 1.0), 0.0, 1e-6);
  EXPECT_NEAR(r.position, 0.1234567, lsb);
}

TEST(Xm430Servo, VoltageLimitsTorqueAtSpeed) {
  ServoParams p;
  Xm430Servo dut(p);
  dut.set_goal(goal(100.0, 3.2, 4.8));
  // At no-load speed the motor has no torque left in the direction of motion.
  const double tau = dut.direct_torque(kDt, 0.0, p.no_load_speed);
  EXPECT_LE(tau, 1e-9);
}

RawHandCommand good_command(int64_t seq) {
  RawHandCommand c;
  c.seq = seq;
  for (int i = 0; i < kNumMotors; ++i) {
    c.goal_position[i] = 0.5;
    c.torque_enable[i] = true;
    c.current_limit[i] = 0.5;
    c.profile_velocity[i] = 2.0;
  }
  c.goal_position[kMotorPalm] = 0.2;
  return c;
}

TEST(CommandFilter, AcceptsAGoodCommand) {
  CommandFilter dut;
  HandGoals g{};
  EXPECT_EQ(dut.apply(good_command(1), &g), CommandFilter::Verdict::kAccepted);
  EXPECT_DOUBLE_EQ(g[kMotorFinger3].position, 0.5);
  EXPECT_DOUBLE_EQ(g[kMotorPalm].position, 0.2);
  EXPECT_EQ(dut.accepted(), 1);
  EXPECT_EQ(dut.last_seq(), 1);
}

TEST(CommandFilter, RejectsNonFiniteValuesAndCountsThem) {
  CommandFilter dut;
  HandGoals g{};
  for (int field = 0; field < 3; ++field) {
    RawHandCommand c = good_command(10 + field);
    const double bad = field == 1 ? std::numeric_limits<double>::infinity() : std::nan("");
    if (field == 0) c.goal_position[2] = bad;
    if (field == 1) c.current_limit[0] = bad;
    if (field == 2) c.profile_velocity[3] = bad;
    std::string why;
    EXPECT_EQ(dut.apply(c, &g, &why), CommandFilter::Verdict::kRejected);
    EXPECT_NE(why.find("non-finite"), std::string::npos);
  }
  EXPECT_EQ(dut.rejected(), 3);
  EXPECT_EQ(dut.accepted(), 0);
}

TEST(CommandFilter, ClampsOutOfRangeGoalsAndCountsThem) {
  CommandFilter dut;
  HandGoals g{};
  RawHandCommand c = good_command(1);
  c.goal_position[kMotorPalm] = 2.0;            // beyond +-55 deg
  c.goal_position[kMotorRotaryPair] = 50.0;     // far beyond the spool's travel
  c.current_limit[kMotorFinger3] = 7.0;         // beyond 3.21 A
  c.profile_velocity[kMotorFinger4] = 20.0;     // beyond the no-load speed
  EXPECT_EQ(dut.apply(c, &g), CommandFilter::Verdict::kClamped);
  const MotorLimits lim;
  EXPECT_DOUBLE_EQ(g[kMotorPalm].position, lim.motor[kMotorPalm].max_position);
  EXPECT_DOUBLE_EQ(g[kMotorRotaryPair].position, lim.motor[kMotorRotaryPair].max_position);
  EXPECT_DOUBLE_EQ(g[kMotorFinger3].current_limit, lim.motor[kMotorFinger3].max_current);
  EXPECT_DOUBLE_EQ(g[kMotorFinger4].profile_velocity, lim.motor[kMotorFinger4].max_speed);
  EXPECT_EQ(dut.clamped(), 1);
  EXPECT_EQ(dut.accepted(), 1);
}

TEST(CommandFilter, ZeroMeansDriverDefault) {
  CommandFilter dut;
  HandGoals g{};
  RawHandCommand c = good_command(1);
  c.current_limit.fill(0.0);
  c.profile_velocity.fill(0.0);
  EXPECT_EQ(dut.apply(c, &g), CommandFilter::Verdict::kAccepted);
  const MotorLimits lim;
  for (int i = 0; i < kNumMotors; ++i) {
    EXPECT_DOUBLE_EQ(g[i].current_limit, lim.motor[i].default_current);
    EXPECT_DOUBLE_EQ(g[i].profile_velocity, lim.motor[i].default_speed);
  }
}

TEST(CommandFilter, RejectsStaleSequenceButAcceptsARestartedPublisher) {
  CommandFilter dut;
  HandGoals g{};
  EXPECT_EQ(dut.apply(good_command(5), &g), CommandFilter::Verdict::kAccepted);
  EXPECT_EQ(dut.apply(good_command(5), &g), CommandFilter::Verdict::kRejected);  // duplicate
  EXPECT_EQ(dut.apply(good_command(3), &g), CommandFilter::Verdict::kRejected);  // reordered
  EXPECT_EQ(dut.apply(good_command(0), &g), CommandFilter::Verdict::kAccepted);  // publisher restarted
  EXPECT_EQ(dut.rejected(), 2);
}

TEST(CommandFilter, RejectsNegativeLimits) {
  CommandFilter dut;
  HandGoals g{};
  RawHandCommand c = good_command(1);
  c.current_limit[1] = -1.0;
  EXPECT_EQ(dut.apply(c, &g), CommandFilter::Verdict::kRejected);
  c = good_command(2);
  c.profile_velocity[0] = -0.1;
  EXPECT_EQ(dut.apply(c, &g), CommandFilter::Verdict::kRejected);
}

TEST(CommandWatchdog, HoldsThenTurnsTorqueOffWhenCommandsStop) {
  WatchdogConfig cfg;
  cfg.hold_after_s = 0.25;
  cfg.torque_off_after_s = 1.0;
  CommandWatchdog dut(cfg);
  EXPECT_EQ(dut.update(0.5), CommandWatchdog::State::kStarting);
  dut.on_command(1.0);
  EXPECT_EQ(dut.update(1.2), CommandWatchdog::State::kOk);
  EXPECT_EQ(dut.update(1.3), CommandWatchdog::State::kStaleHold);
  EXPECT_EQ(dut.trips(), 1);
  EXPECT_EQ(dut.update(2.1), CommandWatchdog::State::kTorqueOff);
  dut.on_command(2.2);
  EXPECT_EQ(dut.update(2.3), CommandWatchdog::State::kOk);
  EXPECT_EQ(dut.update(2.6), CommandWatchdog::State::kStaleHold);
  EXPECT_EQ(dut.trips(), 2);
}

}  // namespace
}  // namespace fg::sim
