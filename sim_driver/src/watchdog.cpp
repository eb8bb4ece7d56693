#include "fg/sim/watchdog.hpp"

namespace fg::sim {

CommandWatchdog::CommandWatchdog(WatchdogConfig config) : config_(config) {}

void CommandWatchdog::on_command(double now_s) {
  seen_command_ = true;
  last_command_s_ = now_s;
  state_ = State::kOk;
}

double CommandWatchdog::silence(double now_s) const { return now_s - last_command_s_; }

CommandWatchdog::State CommandWatchdog::update(double now_s) {
  if (!seen_command_) {
    state_ = State::kStarting;
    return state_;
  }
  const double quiet = silence(now_s);
  State next = State::kOk;
  if (config_.torque_off_after_s > 0.0 && quiet > config_.torque_off_after_s) {
    next = State::kTorqueOff;
  } else if (quiet > config_.hold_after_s) {
    next = State::kStaleHold;
  }
  if (next != State::kOk && state_ == State::kOk) ++trips_;
  state_ = next;
  return state_;
}

const char* to_string(CommandWatchdog::State state) {
  switch (state) {
    case CommandWatchdog::State::kStarting: return "starting";
    case CommandWatchdog::State::kOk: return "ok";
    case CommandWatchdog::State::kStaleHold: return "stale_hold";
    case CommandWatchdog::State::kTorqueOff: return "torque_off";
  }
  return "?";
}

}  // namespace fg::sim
