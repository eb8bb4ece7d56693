// The sim_driver process's logic on the bus: takes HAND_COMMAND and PERTURBATION, drives the HandSim,
// publishes HAND_STATUS (what four XM430s report, 200 Hz), SIM_TRUTH (200 Hz) and HEALTH, and keeps time
// in either clock mode:
//   real  physics follows wall time (a 200 Hz fixed-rate loop steps it to the wall clock and reports the
//         real-time factor; a gap over 0.1 s is skipped, not burst through);
//   sim   lockstep clock master: ticks at its status times and whenever a participant asked, waits for
//         every participant's SIM_ACK, then steps physics exactly to the next tick.
// With a MotorLink (sim_driver --servo-bus pty) the motors are not on LCM: their goals come from the link
// before every advance and their readings go back to it after, HAND_COMMAND is not subscribed and
// HAND_STATUS not published (hw_driver does both, through the link's servo protocol); SIM_TRUTH, HEALTH,
// PERTURBATION and the clock stay here.
// Tests drive it in-process on memq:// through tick_at()/advance_to().
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fg/common/bus.hpp"
#include "fg/common/health.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/sim/hand_sim.hpp"
#include "fg/sim/motor_command.hpp"
#include "fg/sim/watchdog.hpp"
#include "fglcm/hand_command_t.hpp"
#include "fglcm/hand_status_t.hpp"
#include "fglcm/perturbation_t.hpp"
#include "fglcm/sim_truth_t.hpp"

namespace fg::sim {

// Health codes of sim_driver (health_t.code).
enum HealthCode : int32_t {
  kHealthOk = 0,
  kHealthNoCommand = 1,     // WARN: watchdog holding the last goals (with a MotorLink: no servo traffic)
  kHealthTorqueOff = 2,     // WARN: watchdog turned torque off
  kHealthDropped = 3,       // WARN: the object fell out of the hand (truth)
  kHealthDiverged = 4,      // FAULT: MuJoCo diverged and reset its state; the run is invalid
  kHealthParticipant = 5,   // FAULT: a lockstep participant stopped acknowledging and was dropped
  kHealthSlow = 6,          // WARN: real-time factor below 0.9 (real clock)
};

// The motors' side of the simulation when they are driven by something other than HAND_COMMAND (the
// virtual Dynamixel bus of servo_link.hpp). Called on the simulation's thread only; an implementation
// shared with another thread locks inside.
class MotorLink {
 public:
  virtual ~MotorLink() = default;
  // The goals the motors are driven with now (called before each physics advance).
  virtual HandGoals goals() = 0;
  // What the motors' sensors read after the advance.
  virtual void report(const std::array<ServoReading, kNumMotors>& readings) = 0;
  // Instructions received from the driver so far (for the no-traffic warning).
  virtual int64_t traffic() const = 0;
};

struct DriverOptions {
  double status_rate_hz = 200.0;        // HAND_STATUS and SIM_TRUTH, Hz
  WatchdogConfig watchdog;
  double pedestal_retract_delay_s = 1.5;  // s after the first accepted command; < 0 never
  MotorLimits limits;
};

class DriverNode {
 public:
  // Without `link` the motors follow HAND_COMMAND and HAND_STATUS is published (the default); with it they
  // follow link->goals() and neither channel is touched. `link` must outlive the node.
  DriverNode(Bus& bus, HandSim& sim, const DriverOptions& options, MotorLink* link = nullptr);

  // Stack time of the simulation now, microseconds (simulated time since reset in lockstep).
  int64_t sim_utime() const { return sim_utime_; }
  // Handles what is due at the current simulated time: watchdog, status if its period came, and truth if
  // `publish_truth` (every tick in real time; in lockstep only where a participant is due).
  // `stack_utime` stamps HAND_STATUS and SIM_TRUTH (wall time in real mode, = sim time in lockstep).
  void tick(int64_t stack_utime, bool publish_truth = true);
  // Steps physics to simulated time `utime` (>= sim_utime()).
  void advance_to(int64_t utime);
  // Next simulated time a status is due, microseconds.
  int64_t next_status_utime() const { return next_status_utime_; }

  void set_realtime_factor(double rtf) { rtf_ = rtf; }
  void set_overruns(int64_t n) { overruns_ = n; }
  // Marks a lockstep participant dropped (HEALTH fault).
  void participant_dropped(const std::string& name);

  // Counters (also in HAND_STATUS).
  int64_t commands_accepted() const { return filter_.accepted(); }
  int64_t commands_rejected() const { return filter_.rejected() + (commands_ ? commands_->rejected() : 0); }
  int64_t commands_clamped() const { return filter_.clamped(); }
  int64_t perturbations_applied() const { return perturbations_applied_; }
  int64_t perturbations_rejected() const { return perturbations_rejected_ + perturb_sub_.rejected(); }
  int64_t status_published() const { return status_seq_; }
  CommandWatchdog::State watchdog_state() const { return watchdog_.state(); }
  int8_t driver_state() const;
  const HandSim& sim() const { return sim_; }
  HealthReporter& health() { return health_; }

  fglcm::hand_status_t make_status(int64_t stack_utime) const;
  // Stamped with stack time like HAND_STATUS (= simulated time in lockstep, wall time in real time), so the
  // tracker's capture times and the scoring line up with everything else on the bus.
  fglcm::sim_truth_t make_truth(int64_t stack_utime) const;

 private:
  void on_command(const fglcm::hand_command_t& msg);
  void on_perturbation(const fglcm::perturbation_t& msg);
  void apply_watchdog();
  void update_health();
  void exchange_with_link_before();

  Bus& bus_;
  HandSim& sim_;
  DriverOptions options_;
  CommandFilter filter_;
  CommandWatchdog watchdog_;
  MotorLink* link_ = nullptr;
  std::optional<SafeSubscriber<fglcm::hand_command_t>> commands_;  // not with a link
  SafeSubscriber<fglcm::perturbation_t> perturb_sub_;
  HealthReporter health_;

  HandGoals commanded_{};
  bool torque_off_applied_ = false;
  int64_t sim_utime_ = 0;
  int64_t period_us_ = 5000;
  int64_t next_status_utime_ = 0;
  int64_t status_seq_ = 0;
  int64_t perturbations_applied_ = 0;
  int64_t perturbations_rejected_ = 0;
  double rtf_ = 0.0;
  int64_t overruns_ = 0;
  std::string dropped_participant_;
  std::deque<int64_t> status_times_;  // stack times of the statuses of the last second
  bool link_torque_seen_ = false;     // link: the driver has turned a servo's torque on
  int64_t link_traffic_ = 0;
  double link_traffic_s_ = 0.0;       // simulated time the link's traffic count last changed
};

}  // namespace fg::sim
