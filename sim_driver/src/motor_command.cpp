#include "fg/sim/motor_command.hpp"

#include <algorithm>
#include <cmath>

namespace fg::sim {

const char* motor_name(int motor) {
  switch (motor) {
    case kMotorRotaryPair: return "rotary_pair";
    case kMotorFinger3: return "finger_3";
    case kMotorFinger4: return "finger_4";
    case kMotorPalm: return "palm";
    default: return "unknown";
  }
}

CommandFilter::CommandFilter(MotorLimits limits) : limits_(limits) {}

HandGoals CommandFilter::initial_goals() const {
  HandGoals g{};
  for (int i = 0; i < kNumMotors; ++i) {
    g[i].position = std::clamp(0.0, limits_.motor[i].min_position, limits_.motor[i].max_position);
    g[i].current_limit = limits_.motor[i].default_current;
    g[i].profile_velocity = limits_.motor[i].default_speed;
    g[i].torque_enable = true;
  }
  return g;
}

CommandFilter::Verdict CommandFilter::apply(const RawHandCommand& cmd, HandGoals* out, std::string* why) {
  auto reject = [&](const std::string& reason) {
    ++rejected_;
    if (why) *why = reason;
    return Verdict::kRejected;
  };
  for (int i = 0; i < kNumMotors; ++i) {
    if (!std::isfinite(cmd.goal_position[i]) || !std::isfinite(cmd.current_limit[i]) ||
        !std::isfinite(cmd.profile_velocity[i])) {
      return reject(std::string("non-finite value for motor ") + motor_name(i));
    }
    if (cmd.current_limit[i] < 0.0) return reject(std::string("negative current limit for ") + motor_name(i));
    if (cmd.profile_velocity[i] < 0.0) return reject(std::string("negative speed for ") + motor_name(i));
  }
  // A publisher that restarts begins again at 0 or 1: take it as a new stream (hand_command_t.seq is
  // strictly increasing per publisher). Anything else not after the last accepted one is a stale,
  // duplicated or replayed datagram.
  const bool restart = cmd.seq <= 1 && last_seq_ > 1;
  if (cmd.seq <= last_seq_ && !restart) {
    return reject("sequence " + std::to_string(cmd.seq) + " not after " + std::to_string(last_seq_));
  }

  bool clamped = false;
  std::string clamp_note;
  HandGoals goals{};
  for (int i = 0; i < kNumMotors; ++i) {
    const MotorRange& r = limits_.motor[i];
    auto limit = [&](double v, double lo, double hi, const char* what) {
      const double c = std::clamp(v, lo, hi);
      if (c != v) {
        clamped = true;
        if (clamp_note.empty()) clamp_note = std::string(what) + " of " + motor_name(i) + " clamped";
      }
      return c;
    };
    goals[i].position = limit(cmd.goal_position[i], r.min_position, r.max_position, "goal");
    goals[i].current_limit = cmd.current_limit[i] == 0.0
                                 ? r.default_current
                                 : limit(cmd.current_limit[i], 0.0, r.max_current, "current limit");
    goals[i].profile_velocity = cmd.profile_velocity[i] == 0.0
                                    ? r.default_speed
                                    : limit(cmd.profile_velocity[i], 0.0, r.max_speed, "speed");
    goals[i].torque_enable = cmd.torque_enable[i];
  }
  last_seq_ = cmd.seq;
  ++accepted_;
  *out = goals;
  if (clamped) {
    ++clamped_;
    if (why) *why = clamp_note;
    return Verdict::kClamped;
  }
  if (why) why->clear();
  return Verdict::kAccepted;
}

}  // namespace fg::sim
