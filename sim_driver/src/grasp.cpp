#include "fg/sim/grasp.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace fg::sim {

const char* to_string(HoldPair pair) {
  switch (pair) {
    case HoldPair::kRotaryPair: return "rotary_pair";
    case HoldPair::kPushPair: return "push_pair";
    case HoldPair::kAllFour: return "all_four";
  }
  return "?";
}

GraspParams grasp_params(const std::string& object) {
  GraspParams p;
  if (object == "truck" || object == "duck" || object == "bunny") {
    p.rotary_current = 0.60;  // lighter objects (30-37 g): 77 N of differential tension
    p.push_current = 0.25;
  }
  return p;
}

std::vector<HoldPair> suitable_holds(const std::string& object) {
  if (object == "duck" || object == "bunny") return {HoldPair::kRotaryPair};
  return {HoldPair::kRotaryPair, HoldPair::kPushPair};
}

ScriptedGrasp::ScriptedGrasp(const GraspParams& params, HoldPair final_pair) : p_(params), pair_(final_pair) {}

double ScriptedGrasp::settled_time() const { return pair_ == HoldPair::kRotaryPair ? 3.5 : 5.0; }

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
  if (pair_ != HoldPair::kRotaryPair && t >= 2.0) {
    g[kMotorFinger3].position = g[kMotorFinger4].position = p_.push_goal;
  }
  if (pair_ == HoldPair::kPushPair && t >= 3.0) g[kMotorRotaryPair].position = p_.open_goal;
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
  return run_hold_trial(sim, pair, hold_s, grasp_params(sim->object_name()));
}

HoldResult run_hold_trial(HandSim* sim, HoldPair pair, double hold_s, const GraspParams& params,
                          const Pose* start) {
  sim->reset();
  if (start != nullptr) sim->place_object(*start);
  const ScriptedGrasp script(params, pair);
  const double t0 = sim->time();
  sim->schedule_pedestal_retraction(script.pedestal_delay());
  const double end = script.settled_time() + hold_s;
  std::vector<int> pads;
  if (pair != HoldPair::kPushPair) pads.insert(pads.end(), {1, 2});
  if (pair != HoldPair::kRotaryPair) pads.insert(pads.end(), {3, 4});
  HoldResult r;
  bool started = false;
  Pose pose0;
  std::vector<double> slid(pads.size(), 0.0);
  const double dt = sim->timestep();
  while (sim->time() - t0 < end && !sim->dropped() && !sim->diverged()) {
    sim->set_goals(script.goals_at(sim->time() - t0));
    if (!started) {
      sim->step(5);
      if (sim->time() - t0 >= script.settled_time()) {
        started = true;
        pose0 = sim->object_state().pose;
      }
      continue;
    }
    sim->step(1);
    for (size_t i = 0; i < pads.size(); ++i) {
      bool touching = false;
      slid[i] += sim->pad_slip_speed(pads[i], &touching) * dt;
      if (!touching) r.contact_lost = true;
    }
    const Pose p = sim->object_state().pose;
    r.displacement_mm = std::max(r.displacement_mm, dist_mm(p.position, pose0.position));
    r.rotation_deg = std::max(r.rotation_deg, quat_angle_deg(p.orientation, pose0.orientation));
  }
  for (double s : slid) r.slip_mm = std::max(r.slip_mm, 1e3 * s);
  r.dropped = sim->dropped() || sim->diverged() || !started;
  r.contacts_end = sim->object_hand_contacts();
  r.sim_seconds = sim->time() - t0;
  return r;
}

}  // namespace fg::sim
