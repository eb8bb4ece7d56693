#include "fg/sim/grasp.hpp"

#include <algorithm>
#include <cmath>

namespace fg::sim {

const char* to_string(HoldPair pair) { return pair == HoldPair::kRotaryPair ? "rotary_pair" : "push_pair"; }

GraspParams grasp_params(const std::string& object) {
  GraspParams p;
  if (object == "sphere") {
    p.push_current = 0.30;
  } else if (object == "truck" || object == "duck" || object == "bunny") {
    p.rotary_current = 0.78;
    p.push_current = 0.30;
  }
  return p;
}

ScriptedGrasp::ScriptedGrasp(const GraspParams& params, HoldPair final_pair) : p_(params), pair_(final_pair) {}

double ScriptedGrasp::settled_time() const { return pair_ == HoldPair::kRotaryPair ? 2.5 : 4.5; }

HandGoals ScriptedGrasp::goals_at(double t) const {
  CommandFilter defaults;
  HandGoals g = defaults.initial_goals();
  for (auto& m : g) m.profile_velocity = p_.speed;
  g[kMotorRotaryPair].position = p_.rotary_goal;
  g[kMotorRotaryPair].current_limit = p_.rotary_current;
  g[kMotorFinger3].position = p_.open_goal;
  g[kMotorFinger4].position = p_.open_goal;
  g[kMotorFinger3].current_limit = g[kMotorFinger4].current_limit = p_.push_current;
  g[kMotorPalm].position = 0.0;
  if (pair_ == HoldPair::kPushPair) {
    if (t >= 2.0) g[kMotorFinger3].position = g[kMotorFinger4].position = p_.push_goal;
    if (t >= 3.0) g[kMotorRotaryPair].position = p_.open_goal;
  }
  return g;
}

namespace {

double quat_angle_deg(const Quat& a, const Quat& b) {
  const double dot = std::abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  return 2.0 * std::acos(std::min(1.0, dot)) * 180.0 / M_PI;
}

double dist_mm(const Vec3& a, const Vec3& b) {
  return 1e3 * std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

HoldResult run_hold_trial(HandSim* sim, HoldPair pair, double hold_s) {
  sim->reset();
  const ScriptedGrasp script(grasp_params(sim->object_name()), pair);
  const double t0 = sim->time();
  sim->schedule_pedestal_retraction(script.pedestal_delay());
  const double end = script.settled_time() + hold_s;
  const int pads[2] = {pair == HoldPair::kRotaryPair ? 1 : 3, pair == HoldPair::kRotaryPair ? 2 : 4};
  HoldResult r;
  bool started = false;
  Vec3 pad0[2]{};
  Pose pose0;
  while (sim->time() - t0 < end && !sim->dropped() && !sim->diverged()) {
    sim->set_goals(script.goals_at(sim->time() - t0));
    sim->step(5);
    if (!started && sim->time() - t0 >= script.settled_time()) {
      started = true;
      for (int i = 0; i < 2; ++i) pad0[i] = sim->pad_in_object(pads[i]);
      pose0 = sim->object_state().pose;
    }
    if (started) {
      for (int i = 0; i < 2; ++i) r.slip_mm = std::max(r.slip_mm, dist_mm(sim->pad_in_object(pads[i]), pad0[i]));
      const Pose p = sim->object_state().pose;
      r.displacement_mm = std::max(r.displacement_mm, dist_mm(p.position, pose0.position));
      r.rotation_deg = std::max(r.rotation_deg, quat_angle_deg(p.orientation, pose0.orientation));
    }
  }
  r.dropped = sim->dropped() || sim->diverged() || !started;
  r.contacts_end = sim->object_hand_contacts();
  r.sim_seconds = sim->time() - t0;
  return r;
}

}  // namespace fg::sim
