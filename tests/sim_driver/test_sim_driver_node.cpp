// sim_driver on the bus, in-process on memq:// in lockstep (no network): a fake 60 Hz controller
// participant commands the hand through HAND_COMMAND and reads HAND_STATUS / SIM_TRUTH / HEALTH.
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <algorithm>
#include <mujoco/mujoco.h>

#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/lockstep.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/sim/driver_loops.hpp"
#include "fg/sim/driver_node.hpp"
#include "fg/sim/grasp.hpp"
#include "fglcm/health_t.hpp"
#include "fglcm/sim_ack_t.hpp"
#include "fglcm/sim_clock_t.hpp"

namespace fg::sim {
namespace {

using fglcm::hand_command_t;
using fglcm::hand_status_t;
using fglcm::health_t;

hand_command_t command_from(const HandGoals& g, int64_t seq, int64_t utime) {
  hand_command_t c{};
  c.utime = utime;
  c.seq = seq;
  for (int i = 0; i < kNumMotors; ++i) {
    c.goal_position[i] = g[i].position;
    c.torque_enable[i] = g[i].torque_enable;
    c.current_limit[i] = g[i].current_limit;
    c.profile_velocity[i] = g[i].profile_velocity;
  }
  return c;
}

// A lockstep participant standing in for the controller: at every k/60 s it may publish a command.
class FakeController {
 public:
  using Act = std::function<void(FakeController&, int64_t utime)>;
  FakeController(Bus& bus, Act act)
      : bus_(bus), act_(std::move(act)), clock_(bus, channels::kSimClock), status_(bus, channels::kHandStatus),
        truth_(bus, channels::kSimTruth), health_(bus, channels::kHealth) {
    clock_.set_callback([this](const fglcm::sim_clock_t& m) { on_clock(m); });
    status_.set_callback([this](const hand_status_t& s) { statuses.push_back(s); });
    truth_.set_callback([this](const fglcm::sim_truth_t& t) { truths.push_back(t); });
    health_.set_callback([this](const health_t& h) { healths.push_back(h); });
  }
  void send(const hand_command_t& c) { bus_.publish(channels::kHandCommand, c); }
  void send_raw(const void* data, unsigned size) { bus_.publish_raw(channels::kHandCommand, data, size); }
  void publish_perturbation(const fglcm::perturbation_t& p) { bus_.publish(channels::kPerturbation, p); }
  int64_t next_seq() { return ++seq_; }

  std::vector<int64_t> act_times;
  std::vector<hand_status_t> statuses;
  std::vector<fglcm::sim_truth_t> truths;
  std::vector<health_t> healths;

 private:
  void on_clock(const fglcm::sim_clock_t& m) {
    fglcm::sim_ack_t a{};
    a.participant = health_t::PROC_CONTROLLER;
    if (m.tick == fg::kRollCallTick) {  // the driver's roll call before the run
      a.tick = m.tick;
      bus_.publish(channels::kSimAck, a);
      return;
    }
    if (m.utime >= next_due_) {
      act_times.push_back(m.utime);
      act_(*this, m.utime);
      ++k_;
      next_due_ = static_cast<int64_t>(std::llround(k_ * 1e6 / 60.0));
    }
    a.utime = m.utime;
    a.tick = m.tick;
    a.next_due_utime = next_due_;
    bus_.publish(channels::kSimAck, a);
  }
  Bus& bus_;
  Act act_;
  SafeSubscriber<fglcm::sim_clock_t> clock_;
  SafeSubscriber<hand_status_t> status_;
  SafeSubscriber<fglcm::sim_truth_t> truth_;
  SafeSubscriber<health_t> health_;
  int64_t k_ = 0;
  int64_t next_due_ = 0;
  int64_t seq_ = 0;
};

struct Rig {
  Rig() : bus("memq://") {
    SimConfig c;
    c.object = "cube";
    c.models_dir = FG_SIM_TEST_MODELS_DIR;
    sim = std::make_unique<HandSim>(c);
    DriverOptions o;
    o.pedestal_retract_delay_s = 0.5;
    node = std::make_unique<DriverNode>(bus, *sim, o);
  }
  LoopReport run(double seconds) {
    LoopOptions lo;
    lo.duration_s = seconds;
    lo.participants = {health_t::PROC_CONTROLLER};
    lo.startup_timeout_s = 5.0;
    lo.ack_timeout_s = 5.0;
    return run_lockstep(bus, *node, lo);
  }
  Bus bus;
  std::unique_ptr<HandSim> sim;
  std::unique_ptr<DriverNode> node;
};

// The canonical pinch, commanded through the bus at 60 Hz until `stop_s`.
FakeController::Act pinch_until(double stop_s) {
  return [stop_s](FakeController& fc, int64_t utime) {
    if (utime * 1e-6 >= stop_s) return;
    const ScriptedGrasp script(grasp_params("cube"), HoldPair::kRotaryPair);
    fc.send(command_from(script.goals_at(utime * 1e-6), fc.next_seq(), utime));
  };
}

TEST(DriverNode, LockstepTicksTheControllerAtExactFrameTimesAndStatusAt200Hz) {
  Rig rig;
  FakeController fc(rig.bus, pinch_until(100.0));
  const LoopReport rep = rig.run(2.0);
  EXPECT_NEAR(rep.sim_s, 2.0, 1e-6);
  ASSERT_GE(fc.act_times.size(), 120u);
  for (size_t k = 0; k < fc.act_times.size(); ++k) {
    EXPECT_EQ(fc.act_times[k], static_cast<int64_t>(std::llround(k * 1e6 / 60.0)));
  }
  // 200 Hz status in simulated time: 2 s -> 400 (+1 at t = 0).
  EXPECT_NEAR(static_cast<double>(fc.statuses.size()), 401.0, 1.0);
  // Truth exactly at the ticks a participant is due at (the camera renders the state of that instant),
  // and at no other: the status-only ticks carry no truth in lockstep.
  ASSERT_EQ(fc.truths.size(), fc.act_times.size());
  for (size_t k = 0; k < fc.act_times.size(); ++k) EXPECT_EQ(fc.truths[k].utime, fc.act_times[k]) << k;
  const hand_status_t& last = fc.statuses.back();
  EXPECT_EQ(last.driver_state, hand_status_t::DRIVER_OK);
  EXPECT_GT(last.last_command_seq, 100);
  EXPECT_EQ(last.commands_rejected, 0);
  EXPECT_EQ(last.commands_clamped, 0);
  EXPECT_NEAR(last.bus_rate_hz, 200.0, 1.0);
  // The rotary-pair spool stalled on the cube at its current limit; the palm holds at 0.
  EXPECT_GT(last.present_position[kMotorRotaryPair], 0.2);
  EXPECT_NEAR(last.present_current[kMotorRotaryPair], grasp_params("cube").rotary_current, 0.05);
  EXPECT_NEAR(last.present_position[kMotorPalm], 0.0, 0.01);
  EXPECT_FALSE(fc.truths.back().object_dropped);
  EXPECT_EQ(fc.truths.back().num_geoms, 17);
  EXPECT_STREQ(reinterpret_cast<const char*>(fc.truths.back().object_name), "cube");
  // Statuses are strictly ordered.
  for (size_t i = 1; i < fc.statuses.size(); ++i) EXPECT_GT(fc.statuses[i].seq, fc.statuses[i - 1].seq);
}

TEST(DriverNode, WatchdogHoldsAndSaysSoWhenCommandsStop) {
  Rig rig;
  FakeController fc(rig.bus, pinch_until(2.0));  // commands stop at 2 s
  rig.run(3.0);
  ASSERT_FALSE(fc.statuses.empty());
  const hand_status_t* at_1s = nullptr;
  const hand_status_t* at_3s = &fc.statuses.back();
  for (const auto& s : fc.statuses) {
    if (s.utime == 1000000) at_1s = &s;
  }
  ASSERT_NE(at_1s, nullptr);
  EXPECT_EQ(at_1s->driver_state, hand_status_t::DRIVER_OK);
  EXPECT_EQ(at_3s->driver_state, hand_status_t::DRIVER_STALE_HOLD);
  // It went stale within one status period of the 0.25 s watchdog time.
  int64_t first_stale = -1;
  for (const auto& s : fc.statuses) {
    if (s.driver_state == hand_status_t::DRIVER_STALE_HOLD) {
      first_stale = s.utime;
      break;
    }
  }
  const int64_t last_command = fc.act_times.size() > 0 ? static_cast<int64_t>(std::llround(119 * 1e6 / 60.0)) : 0;
  EXPECT_GT(first_stale, last_command + 250000 - 1);
  EXPECT_LT(first_stale, last_command + 250000 + 10000);
  // HEALTH says so.
  bool warned = false;
  for (const auto& h : fc.healths) warned |= h.code == kHealthNoCommand && h.severity == health_t::SEV_WARN;
  EXPECT_TRUE(warned);
  // Holding: the grasp keeps its force and the cube stays in the hand.
  EXPECT_NEAR(at_3s->present_current[kMotorRotaryPair], grasp_params("cube").rotary_current, 0.05);
  EXPECT_FALSE(fc.truths.back().object_dropped);
}

TEST(DriverNode, BadCommandsAreRejectedOrClampedAndCounted) {
  Rig rig;
  FakeController fc(rig.bus, [](FakeController& f, int64_t utime) {
    const ScriptedGrasp script(grasp_params("cube"), HoldPair::kRotaryPair);
    hand_command_t c = command_from(script.goals_at(utime * 1e-6), f.next_seq(), utime);
    if (utime == static_cast<int64_t>(std::llround(10 * 1e6 / 60.0))) {
      c.goal_position[kMotorFinger3] = std::nan("");  // rejected by the validator
    } else if (utime == static_cast<int64_t>(std::llround(11 * 1e6 / 60.0))) {
      c.goal_position[kMotorPalm] = 3.0;  // beyond +-55 deg: clamped
    } else if (utime == static_cast<int64_t>(std::llround(12 * 1e6 / 60.0))) {
      // A datagram of the wrong size: a valid encoding with two bytes cut off.
      std::vector<uint8_t> buf(static_cast<size_t>(c.getEncodedSize()));
      c.encode(buf.data(), 0, static_cast<int>(buf.size()));
      f.send_raw(buf.data(), static_cast<unsigned>(buf.size() - 2));
      return;
    } else if (utime == static_cast<int64_t>(std::llround(13 * 1e6 / 60.0))) {
      c.seq = 5;  // replayed old sequence number: rejected (the next one continues)
      c.goal_position[kMotorPalm] = 0.5;
    }
    f.send(c);
  });
  rig.run(0.5);
  const hand_status_t& last = fc.statuses.back();
  EXPECT_EQ(last.commands_rejected, 3);  // NaN, truncated datagram, replayed seq
  EXPECT_EQ(last.commands_clamped, 1);
  EXPECT_EQ(last.driver_state, hand_status_t::DRIVER_OK);
  // The clamped palm goal was followed to the limit and back; the replayed one never applied.
  EXPECT_NEAR(last.present_position[kMotorPalm], 0.0, 0.02);
  EXPECT_EQ(rig.node->commands_accepted() + 3, static_cast<int64_t>(fc.act_times.size()));
}

TEST(DriverNode, PerturbationMovesTheHeldObject) {
  Rig rig;
  FakeController fc(rig.bus, [](FakeController& f, int64_t utime) {
    pinch_until(100.0)(f, utime);
    if (utime == static_cast<int64_t>(std::llround(180 * 1e6 / 60.0))) {  // at 3 s, held
      fglcm::perturbation_t p{};
      p.id = 1;
      p.force[0] = 2.0;  // along the pinch axle: the differential lets the pair follow
      p.duration = 0.3;
      f.publish_perturbation(p);
      p.id = 2;
      p.force[0] = 50.0;  // beyond 20 N: rejected
      f.publish_perturbation(p);
    }
  });
  rig.run(3.6);
  ASSERT_GT(fc.truths.size(), 200u);  // 60 Hz in lockstep
  const auto at = std::find_if(fc.truths.begin(), fc.truths.end(), [](const auto& m) { return m.utime == 2950000; });
  ASSERT_NE(at, fc.truths.end());  // 2.95 s (frame 177), before the push
  const auto& before = *at;
  const auto& after = fc.truths.back();
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += std::pow(after.object_position[i] - before.object_position[i], 2);
  EXPECT_GT(std::sqrt(d2), 0.002);  // pushed at least 2 mm (it may fall out: that is fine)
  EXPECT_EQ(rig.node->perturbations_applied(), 1);
  EXPECT_EQ(rig.node->perturbations_rejected(), 1);
}

TEST(DriverNode, DivergenceIsAFaultInStatusAndHealth) {
  Rig rig;
  SafeSubscriber<health_t> health(rig.bus, channels::kHealth);
  mjModel* m = const_cast<mjModel*>(rig.sim->model());
  m->opt.timestep = 0.2;
  for (int j = 0; j < m->njnt; ++j) m->jnt_stiffness[j] *= 1e4;
  for (int k = 1; k <= 40 && !rig.sim->diverged(); ++k) {
    rig.node->advance_to(k * 200000);
    rig.node->tick(rig.node->sim_utime());
  }
  rig.node->tick(rig.node->sim_utime());
  rig.bus.poll();
  ASSERT_TRUE(rig.sim->diverged());
  EXPECT_EQ(rig.node->driver_state(), hand_status_t::DRIVER_FAULT);
  EXPECT_EQ(rig.node->make_status(0).bus_errors, 1);
  EXPECT_GT(rig.node->make_truth(rig.node->sim_utime()).sim_warnings, 0);
  ASSERT_TRUE(health.has_message());
  EXPECT_EQ(health.latest().severity, health_t::SEV_FAULT);
  EXPECT_EQ(health.latest().code, kHealthDiverged);
}

}  // namespace
}  // namespace fg::sim
