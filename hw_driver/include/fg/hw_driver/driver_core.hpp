// The hardware driver's logic, without transport: takes validated hand commands, runs one Dynamixel bus
// cycle per tick on a HandBus, and produces the hand status. States follow hand_status_t.DRIVER_*.
//
// One cycle (the 2 ms bus-time budget at 1 Mbps holds for any cycle):
//   1. torque-off writes that are due (stale policy, commanded off, fault) - never deferred;
//   2. SyncWrite Goal Position (116) of every reachable servo;
//   3. at most one optional transaction, by priority: watchdog re-arm, hardware-error read after an
//      alert, torque-on, Goal Current (102), Profile Velocity (112), reset steps, housekeeping read
//      (torque/error block 64..70 or Bus Watchdog 98, round robin, every N cycles);
//   4. SyncRead of Present Current/Velocity/Position (126..135).
//
// Faults: bus faults (CRC, timeout, wrong ID, truncated, status error, noise) are counted and reported
// and the driver carries on; a servo failing max_consecutive_errors cycles in a row is "lost" (latched).
// A hardware error (overload, overheating, electrical shock, encoder, input voltage) read after an alert
// bit latches DRIVER_FAULT: goals freeze, torque stays off on the faulted servo.
// Reset (hand_command_t has no reset field): after a fault, a command with torque_enable false on all
// four motors followed by one with torque_enable true on all four reboots the faulted servos, waits for
// them to answer a ping, restores their RAM settings and resumes.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "fg/hw_driver/config.hpp"
#include "fg/hw_driver/hand_bus.hpp"

namespace fg::hw_driver {

using Clock = std::chrono::steady_clock;

// Same values as fglcm::hand_status_t::DRIVER_*.
enum class DriverState : std::int8_t { kOk = 0, kStaleHold = 1, kTorqueOff = 2, kFault = 3, kStarting = 4 };
const char* driver_state_name(DriverState s);

struct CommandIn {
  std::int64_t seq = 0;
  std::array<double, kNumMotors> goal_position{};     // rad
  std::array<bool, kNumMotors> torque_enable{};
  std::array<double, kNumMotors> current_limit{};     // A, 0 = default
  std::array<double, kNumMotors> profile_velocity{};  // rad/s, 0 = default
};

struct StatusOut {
  std::int64_t seq = 0;
  std::int64_t last_command_seq = -1;
  std::array<double, kNumMotors> present_position{};  // rad, command frame
  std::array<double, kNumMotors> present_velocity{};  // rad/s
  std::array<double, kNumMotors> present_current{};   // A
  std::array<std::uint8_t, kNumMotors> hardware_error{};
  std::array<bool, kNumMotors> torque_enabled{};
  DriverState state = DriverState::kStarting;
  std::int64_t commands_rejected = 0;
  std::int64_t commands_clamped = 0;
  std::int64_t bus_errors = 0;
  double bus_rate_hz = 0.0;
};

struct HealthOut {
  int severity = 0;  // fglcm::health_t::SEV_*
  int code = 0;      // see docs/hw_driver.md "Health codes"
  std::string text;
};

namespace health_code {
constexpr int kOk = 0;
constexpr int kBusFaults = 1;       // WARN: bus faults in the last second
constexpr int kStaleHold = 2;       // WARN: commands stale, holding
constexpr int kStaleTorqueOff = 3;  // WARN: commands stale, torque off
constexpr int kHardwareError = 10;  // FAULT: latched hardware error
constexpr int kServoLost = 11;      // FAULT: a servo stopped answering
constexpr int kResetFailed = 12;    // FAULT: reset did not bring the servos back
constexpr int kStartFailed = 20;    // FATAL: start-up checks failed
}  // namespace health_code

class DriverStartError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CycleInfo {
  std::size_t wire_bytes = 0;     // bytes written + read in the last cycle
  double bus_time_us = 0.0;       // their time on the wire at the configured baud
  double duration_us = 0.0;       // wall time of the last cycle
  const char* optional_op = "";   // which optional transaction ran
};

class HandDriver {
 public:
  HandDriver(HandBus& bus, HwDriverConfig config);

  // Pings every servo, configures it (torque off, EEPROM settings if needed, RAM settings, watchdog).
  // Blocking; throws DriverStartError with a clear reason. A hardware error found here latches a fault.
  void start(Clock::time_point now);
  // A command that passed the transport's validation. Returns false (and counts) if rejected here:
  // non-finite values, a negative current or speed, or a seq not above the last (unless stale).
  bool on_command(const CommandIn& cmd, Clock::time_point now);
  // Counts a command rejected upstream (by the subscriber's validator) in commands_rejected.
  void count_rejected(std::int64_t n = 1) { rejected_ += n; }
  // One bus cycle.
  const StatusOut& cycle(Clock::time_point now);
  // On exit: torque off on every servo (a process that stops cannot supervise the hand).
  void stop();

  HealthOut health(Clock::time_point now) const;
  // Human-readable fault reports since the last call, e.g. "servo 2 (finger_3): CRC error (sync read reply)".
  // The same text is given at most once a second, with the count of repeats folded into it.
  std::vector<std::string> take_reports();
  const CycleInfo& last_cycle() const { return info_; }
  const FaultCounters& counters() const { return bus_.counters(); }
  std::uint64_t watchdog_trips() const { return watchdog_trips_; }
  DriverState state() const { return status_.state; }
  const StatusOut& status() const { return status_; }
  const HwDriverConfig& config() const { return cfg_; }

  // Raw goal in servo ticks for motor `m` (after clamping); for tests and the bench.
  std::int32_t goal_ticks(std::size_t m) const { return motors_[m].goal_ticks; }

 private:
  struct Motor {
    std::int32_t goal_ticks = 0;
    std::int16_t current_raw = 0;      // desired Goal Current
    std::uint32_t profile_raw = 0;     // desired Profile Velocity
    bool want_torque = false;
    std::int16_t written_current = -1;
    std::int64_t written_profile = -1;
    bool written_torque = false;       // what the servo is believed to have
    bool read_torque = false;          // last read back
    std::uint8_t hw_error = 0;
    bool latched = false;              // hardware error or lost: needs a reset
    bool need_hw_read = false;
    bool rebooting = false;
    int consecutive_errors = 0;
    PresentSample sample;
    bool have_sample = false;
  };
  enum class ResetPhase { kNone, kReboot, kWaitPing, kRestore };

  void apply_command_targets();
  void set_state(DriverState s, Clock::time_point now);
  void latch(std::size_t m, int code, const std::string& why);
  void report(const std::string& text);
  void absorb_events();
  std::string motor_label(int servo_id) const;
  int motor_of(int servo_id) const;
  std::vector<std::uint8_t> reachable_ids() const;
  const char* optional_transaction(Clock::time_point now);
  bool reset_step(Clock::time_point now);
  void configure_servo(std::size_t m, bool startup);
  void read_hw_error(std::size_t m);
  void housekeeping();

  HandBus& bus_;
  HwDriverConfig cfg_;
  std::array<Motor, kNumMotors> motors_;
  StatusOut status_;
  CycleInfo info_;
  CommandIn cmd_;
  bool have_cmd_ = false;
  Clock::time_point last_cmd_time_{};
  Clock::time_point last_cycle_time_{};
  bool cycled_ = false;
  std::int64_t rejected_ = 0;
  std::int64_t clamped_ = 0;
  bool seen_all_off_ = false;
  bool reset_requested_ = false;
  ResetPhase reset_phase_ = ResetPhase::kNone;
  Clock::time_point reset_deadline_{};
  int fault_code_ = 0;
  std::string fault_text_;
  std::uint64_t watchdog_trips_ = 0;
  bool rearm_watchdog_ = false;
  std::size_t housekeeping_index_ = 0;
  std::int64_t cycle_count_ = 0;
  std::deque<Clock::time_point> cycle_times_;
  std::deque<std::pair<Clock::time_point, std::string>> recent_faults_;
  std::vector<std::string> reports_;
  struct Repeat {
    Clock::time_point last{};
    int suppressed = 0;
  };
  std::map<std::string, Repeat> repeats_;  // identical reports within a second are folded
  std::uint8_t watchdog_raw_ = 0;
};

}  // namespace fg::hw_driver
