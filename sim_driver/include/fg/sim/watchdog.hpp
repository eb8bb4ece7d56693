// The servo-bus watchdog: like a Dynamixel's Bus Watchdog (register 98), it notices when commands stop
// arriving. After `hold_after_s` without a command the driver holds the last goals (the grasp keeps its
// force) and reports DRIVER_STALE_HOLD; after `torque_off_after_s` (if > 0) it turns torque off.
// A fresh command clears it. Times are in the driver's clock (simulated time in lockstep).
#pragma once

#include <cstdint>

namespace fg::sim {

struct WatchdogConfig {
  double hold_after_s = 0.25;        // s without a command before holding
  double torque_off_after_s = 0.0;   // s without a command before torque off; <= 0 never
};

class CommandWatchdog {
 public:
  enum class State { kStarting, kOk, kStaleHold, kTorqueOff };

  explicit CommandWatchdog(WatchdogConfig config = {});

  void on_command(double now_s);
  // Re-evaluates the state at `now_s`; returns it. Counts each entry into a stale state.
  State update(double now_s);
  State state() const { return state_; }
  double silence(double now_s) const;  // s since the last command (or since start)
  int64_t trips() const { return trips_; }
  const WatchdogConfig& config() const { return config_; }

 private:
  WatchdogConfig config_;
  State state_ = State::kStarting;
  bool seen_command_ = false;
  double last_command_s_ = 0.0;
  int64_t trips_ = 0;
};

const char* to_string(CommandWatchdog::State state);

}  // namespace fg::sim
