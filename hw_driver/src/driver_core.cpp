#include "fg/hw_driver/driver_core.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fg/hw_driver/dxl/status.hpp"
#include "fg/hw_driver/dxl/units.hpp"

namespace fg::hw_driver {
namespace x = dxl::xm430;

namespace {

constexpr int kSevOk = 0, kSevWarn = 1, kSevFault = 2;
constexpr double kFactoryReturnDelayS = 500e-6;  // XM430 factory Return Delay Time (250 x 2 us)
constexpr double kStartupMarginS = 0.02;
constexpr std::size_t kMaxReports = 256;

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

std::string fmt(double v, int prec = 1) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(prec);
  o << v;
  return o.str();
}

}  // namespace

const char* driver_state_name(DriverState s) {
  switch (s) {
    case DriverState::kOk: return "OK";
    case DriverState::kStaleHold: return "STALE_HOLD";
    case DriverState::kTorqueOff: return "TORQUE_OFF";
    case DriverState::kFault: return "FAULT";
    case DriverState::kStarting: return "STARTING";
  }
  return "?";
}

HandDriver::HandDriver(HandBus& bus, HwDriverConfig config) : bus_(bus), cfg_(std::move(config)) {
  validate(cfg_);
  watchdog_raw_ = dxl::seconds_to_watchdog_raw(cfg_.bus_watchdog_s);
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    const MotorConfig& mc = cfg_.motors[m];
    motors_[m].goal_ticks = mc.slack_offset_ticks;
    motors_[m].current_raw = dxl::amps_to_current_raw(mc.default_current_a);
    motors_[m].profile_raw = dxl::rad_s_to_profile_velocity_raw(mc.default_profile_velocity_rad_s);
  }
}

std::string HandDriver::motor_label(int servo_id) const {
  const int m = motor_of(servo_id);
  if (m < 0) return servo_id < 0 ? std::string("bus") : "ID " + std::to_string(servo_id) + " (not configured)";
  return "servo " + std::to_string(servo_id) + " (" + cfg_.motors[static_cast<std::size_t>(m)].name + ")";
}

int HandDriver::motor_of(int servo_id) const {
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    if (cfg_.motors[m].id == servo_id) return static_cast<int>(m);
  }
  return -1;
}

void HandDriver::report(const std::string& text) {
  const auto now = Clock::now();
  if (repeats_.size() > kMaxReports) repeats_.clear();
  Repeat& r = repeats_[text];
  if (r.last != Clock::time_point{} && now - r.last < std::chrono::seconds(1)) {
    ++r.suppressed;
    return;
  }
  std::string line = text;
  if (r.suppressed > 0) line += " (and " + std::to_string(r.suppressed) + " more in the last second)";
  r.last = now;
  r.suppressed = 0;
  if (reports_.size() < kMaxReports) reports_.push_back(line);
}

std::vector<std::string> HandDriver::take_reports() {
  std::vector<std::string> r;
  r.swap(reports_);
  return r;
}

void HandDriver::absorb_events() {
  const auto now = Clock::now();
  for (const FaultEvent& e : bus_.take_events()) {
    const std::string text = motor_label(e.servo_id) + ": " + fault_kind_name(e.kind) + " (" + e.detail + ")";
    report(text);
    recent_faults_.emplace_back(now, text);
    if (e.kind == FaultKind::kAlert) {
      const int m = motor_of(e.servo_id);
      if (m >= 0) motors_[static_cast<std::size_t>(m)].need_hw_read = true;
    }
  }
  while (recent_faults_.size() > 64) recent_faults_.pop_front();
}

std::vector<std::uint8_t> HandDriver::reachable_ids() const {
  std::vector<std::uint8_t> ids;
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    if (!motors_[m].rebooting) ids.push_back(cfg_.motors[m].id);
  }
  return ids;
}

void HandDriver::set_state(DriverState s, Clock::time_point /*now*/) {
  if (s == status_.state) return;
  report(std::string("driver state ") + driver_state_name(status_.state) + " -> " + driver_state_name(s));
  status_.state = s;
}

void HandDriver::latch(std::size_t m, int code, const std::string& why) {
  Motor& mo = motors_[m];
  if (mo.latched) return;
  mo.latched = true;
  mo.want_torque = false;
  fault_code_ = code;
  fault_text_ = motor_label(cfg_.motors[m].id) + ": " + why;
  report("FAULT latched: " + fault_text_ +
         "; to reset, command torque_enable false on all motors, then true on all motors");
  seen_all_off_ = false;
  set_state(DriverState::kFault, Clock::now());
}

// ---- configuration ------------------------------------------------------------------------------

void HandDriver::configure_servo(std::size_t m, bool startup) {
  const MotorConfig& mc = cfg_.motors[m];
  Motor& mo = motors_[m];
  const std::uint8_t id = mc.id;
  const std::string who = motor_label(id);
  auto write = [&](const dxl::Register& r, std::int64_t v) {
    for (int attempt = 0; attempt < 3; ++attempt) {
      if (bus_.write(id, r, v).ok) return;
    }
    throw DriverStartError(who + ": writing " + std::string(r.name) + " = " + std::to_string(v) + " failed 3 times");
  };
  auto read = [&](const dxl::Register& r) -> std::int64_t {
    for (int attempt = 0; attempt < 3; ++attempt) {
      const Reply rep = bus_.read(id, r.address, r.size);
      if (rep.ok) {
        return r.is_signed ? dxl::get_le_signed(rep.data.data(), r.size) : dxl::get_le(rep.data.data(), r.size);
      }
    }
    throw DriverStartError(who + ": reading " + std::string(r.name) + " failed 3 times");
  };

  write(x::kTorqueEnable, 0);
  mo.written_torque = false;
  mo.read_torque = false;
  if (startup && cfg_.configure_eeprom) {
    // EEPROM: written only when different (flash wear), possible only with torque off.
    if (read(x::kOperatingMode) != x::kModeCurrentBasedPosition) {
      write(x::kOperatingMode, x::kModeCurrentBasedPosition);
      report(who + ": operating mode set to 5 (current-based position)");
    }
    const std::int64_t delay_raw = cfg_.return_delay_us / 2;
    if (read(x::kReturnDelayTime) != delay_raw) {
      write(x::kReturnDelayTime, delay_raw);
      report(who + ": return delay time set to " + std::to_string(cfg_.return_delay_us) + " us");
    }
    const std::int64_t limit_raw = dxl::amps_to_current_raw(mc.current_limit_a);
    if (read(x::kCurrentLimit) != limit_raw) {
      write(x::kCurrentLimit, limit_raw);
      report(who + ": current limit set to " + fmt(mc.current_limit_a, 2) + " A");
    }
  } else if (startup) {
    const auto mode = read(x::kOperatingMode);
    if (mode != x::kModeCurrentBasedPosition) {
      throw DriverStartError(who + ": operating mode is " + std::to_string(mode) +
                             ", need 5 (current-based position); set configure_eeprom or fix it by hand");
    }
  }
  // RAM: lost on every reboot, so written here both at start-up and after a reset.
  write(x::kBusWatchdog, 0);  // clears a tripped watchdog
  write(x::kBusWatchdog, watchdog_raw_);
  write(x::kGoalCurrent, mo.current_raw);
  mo.written_current = mo.current_raw;
  write(x::kProfileVelocity, mo.profile_raw);
  mo.written_profile = mo.profile_raw;
  const auto hw = static_cast<std::uint8_t>(read(x::kHardwareErrorStatus));
  mo.hw_error = hw;
  mo.sample.position_ticks = static_cast<std::int32_t>(read(x::kPresentPosition));
  mo.have_sample = true;
  if (startup) mo.goal_ticks = mo.sample.position_ticks;  // hold where it is until commanded
  write(x::kGoalPosition, mo.goal_ticks);
  if (hw != 0 && startup) {
    latch(m, health_code::kHardwareError,
          "hardware error " + dxl::describe_hardware_error(hw) + " present at start-up");
  }
  if (hw != 0 && !startup) throw DriverStartError(who + ": hardware error " + dxl::describe_hardware_error(hw) + " after reboot");
}

void HandDriver::start(Clock::time_point now) {
  std::vector<std::uint8_t> known;
  for (const auto& mc : cfg_.motors) known.push_back(mc.id);
  bus_.set_known_ids(known);
  bus_.set_return_delay(kFactoryReturnDelayS);
  const double margin = bus_.margin();
  bus_.set_margin(std::max(margin, kStartupMarginS));
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    const MotorConfig& mc = cfg_.motors[m];
    Reply r;
    for (int attempt = 0; attempt < 3 && !r.ok; ++attempt) r = bus_.ping(mc.id);
    if (!r.ok) {
      absorb_events();
      throw DriverStartError(motor_label(mc.id) + " did not answer a ping at " + std::to_string(cfg_.baud) +
                             " bit/s: check 12 V power, the servo ID, its baud rate and the cable");
    }
    const auto model = dxl::get_le(r.data.data(), 2);
    if (model != x::kModelNumberW350) {
      report(motor_label(mc.id) + ": model number " + std::to_string(model) + " (expected XM430-W350 = 1020); "
             "units assume the XM430 control table");
    }
    configure_servo(m, true);
  }
  bus_.set_return_delay(cfg_.return_delay_us * 1e-6);
  bus_.set_margin(margin);
  absorb_events();
  bus_.take_wire_bytes();  // start-up traffic is not a cycle's
  last_cycle_time_ = now;
  if (status_.state != DriverState::kFault) status_.state = DriverState::kStarting;
  report("started: " + std::to_string(kNumMotors) + " servos configured, bus watchdog " +
         std::to_string(static_cast<int>(watchdog_raw_) * 20) + " ms");
}

// ---- commands ------------------------------------------------------------------------------------

bool HandDriver::on_command(const CommandIn& cmd, Clock::time_point now) {
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    const bool finite = std::isfinite(cmd.goal_position[m]) && std::isfinite(cmd.current_limit[m]) &&
                        std::isfinite(cmd.profile_velocity[m]);
    if (!finite || cmd.current_limit[m] < 0.0 || cmd.profile_velocity[m] < 0.0) {
      ++rejected_;
      report("HAND_COMMAND seq " + std::to_string(cmd.seq) + " rejected: motor " + std::to_string(m) +
             " has a non-finite or negative value");
      return false;
    }
  }
  const bool stale = !have_cmd_ || now - last_cmd_time_ > std::chrono::duration<double>(cfg_.command_timeout_s);
  if (have_cmd_ && !stale && cmd.seq <= cmd_.seq) {
    ++rejected_;
    report("HAND_COMMAND seq " + std::to_string(cmd.seq) + " rejected: not above the last accepted seq " +
           std::to_string(cmd_.seq));
    return false;
  }
  cmd_ = cmd;
  have_cmd_ = true;
  last_cmd_time_ = now;
  status_.last_command_seq = cmd.seq;

  const bool all_off = std::none_of(cmd.torque_enable.begin(), cmd.torque_enable.end(), [](bool b) { return b; });
  const bool all_on = std::all_of(cmd.torque_enable.begin(), cmd.torque_enable.end(), [](bool b) { return b; });
  if (status_.state == DriverState::kFault && reset_phase_ == ResetPhase::kNone) {
    if (all_off) seen_all_off_ = true;
    if (all_on && seen_all_off_) {
      seen_all_off_ = false;
      reset_requested_ = true;
      report("reset requested (torque_enable all false -> all true)");
    }
  }
  // Clamp and convert; a command with any clamped value counts once (as sim_driver counts).
  const bool following = status_.state != DriverState::kFault && reset_phase_ == ResetPhase::kNone;
  bool clamped = false;
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    const MotorConfig& mc = cfg_.motors[m];
    Motor& mo = motors_[m];
    if (!cmd.torque_enable[m]) mo.want_torque = false;  // a torque-off request is always honoured
    if (!following) continue;
    double goal = cmd.goal_position[m];
    if (goal < mc.min_rad || goal > mc.max_rad) {
      clamped = true;
      goal = std::clamp(goal, mc.min_rad, mc.max_rad);
    }
    double amps = cmd.current_limit[m] == 0.0 ? mc.default_current_a : cmd.current_limit[m];
    if (amps > mc.current_limit_a) {
      clamped = true;
      amps = mc.current_limit_a;
    }
    double speed = cmd.profile_velocity[m] == 0.0 ? mc.default_profile_velocity_rad_s : cmd.profile_velocity[m];
    if (speed > mc.max_profile_velocity_rad_s) {
      clamped = true;
      speed = mc.max_profile_velocity_rad_s;
    }
    mo.goal_ticks = mc.slack_offset_ticks + mc.direction * dxl::rad_to_ticks(goal);
    mo.current_raw = std::max<std::int16_t>(1, dxl::amps_to_current_raw(amps));
    mo.profile_raw = dxl::rad_s_to_profile_velocity_raw(speed);
  }
  if (clamped) ++clamped_;
  if (following) apply_command_targets();
  return true;
}

void HandDriver::apply_command_targets() {
  const bool stopped = status_.state == DriverState::kTorqueOff || status_.state == DriverState::kFault ||
                       status_.state == DriverState::kStarting || reset_phase_ != ResetPhase::kNone;
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    motors_[m].want_torque = !stopped && !motors_[m].latched && cmd_.torque_enable[m];
  }
}

// ---- the cycle -----------------------------------------------------------------------------------

void HandDriver::read_hw_error(std::size_t m) {
  Motor& mo = motors_[m];
  const std::uint8_t id = cfg_.motors[m].id;
  const Reply r = bus_.read(id, x::kHardwareErrorStatus.address, 1);
  if (!r.ok) return;  // try again next cycle (need_hw_read stays set)
  mo.need_hw_read = false;
  mo.hw_error = r.data[0];
  if (mo.hw_error != 0) {
    latch(m, health_code::kHardwareError,
          "hardware error " + dxl::describe_hardware_error(mo.hw_error) + " (the servo stops itself)");
  } else {
    report(motor_label(id) + ": alert bit set but Hardware Error Status reads 0");
  }
}

void HandDriver::housekeeping() {
  const std::size_t k = housekeeping_index_++ % (2 * kNumMotors);
  const std::size_t m = k / 2;
  Motor& mo = motors_[m];
  if (mo.rebooting) return;
  const std::uint8_t id = cfg_.motors[m].id;
  if (k % 2 == 0) {
    // Torque Enable (64) .. Hardware Error Status (70) in one read.
    const Reply r = bus_.read(id, x::kTorqueEnable.address, 7);
    if (!r.ok) return;
    mo.read_torque = r.data[0] != 0;
    const std::uint8_t hw = r.data[6];
    mo.hw_error = hw;
    if (hw != 0 && !mo.latched) {
      latch(m, health_code::kHardwareError, "hardware error " + dxl::describe_hardware_error(hw));
    }
    if (mo.read_torque != mo.written_torque && !mo.latched) {
      // Torque changed behind our back: a brown-out reboot resets RAM (watchdog, goal current).
      report(motor_label(id) + ": torque reads " + (mo.read_torque ? "on" : "off") + " but was written " +
             (mo.written_torque ? "on" : "off") + "; restoring RAM settings");
      mo.written_torque = mo.read_torque;
      mo.written_current = -1;
      mo.written_profile = -1;
      rearm_watchdog_ = true;
    }
  } else {
    const Reply r = bus_.read(id, x::kBusWatchdog.address, 1);
    if (!r.ok) return;
    const auto wd = static_cast<std::int8_t>(r.data[0]);
    if (wd == -1) {
      ++watchdog_trips_;
      report(motor_label(id) + ": bus watchdog had tripped (servo stopped itself); re-arming");
      rearm_watchdog_ = true;
    } else if (wd != static_cast<std::int8_t>(watchdog_raw_)) {
      report(motor_label(id) + ": bus watchdog reads " + std::to_string(wd) + ", expected " +
             std::to_string(watchdog_raw_) + "; re-arming");
      rearm_watchdog_ = true;
    }
  }
}

bool HandDriver::reset_step(Clock::time_point now) {
  switch (reset_phase_) {
    case ResetPhase::kNone:
      reset_requested_ = false;
      reset_phase_ = ResetPhase::kReboot;
      reset_deadline_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg_.reset_timeout_s));
      for (auto& mo : motors_) mo.want_torque = false;
      return true;
    case ResetPhase::kReboot:
      for (std::size_t m = 0; m < kNumMotors; ++m) {
        if (!motors_[m].latched) continue;
        bus_.reboot(cfg_.motors[m].id);
        motors_[m].rebooting = true;
        motors_[m].written_torque = false;
        report(motor_label(cfg_.motors[m].id) + ": reboot sent");
      }
      reset_phase_ = ResetPhase::kWaitPing;
      return true;
    case ResetPhase::kWaitPing: {
      bool waiting = false;
      for (std::size_t m = 0; m < kNumMotors; ++m) {
        if (!motors_[m].rebooting) continue;
        if (bus_.probe(cfg_.motors[m].id).ok) {
          motors_[m].rebooting = false;
        } else {
          waiting = true;
          break;  // one probe per cycle keeps the bus budget
        }
      }
      if (!waiting) {
        reset_phase_ = ResetPhase::kRestore;
      } else if (now > reset_deadline_) {
        for (std::size_t m = 0; m < kNumMotors; ++m) motors_[m].rebooting = false;
        fault_code_ = health_code::kResetFailed;
        fault_text_ = "reset failed: a rebooted servo did not answer within " + fmt(cfg_.reset_timeout_s, 2) + " s";
        report(fault_text_);
        reset_phase_ = ResetPhase::kNone;
      }
      return true;
    }
    case ResetPhase::kRestore: {
      // A one-off cycle over the usual budget: a few unicast writes per rebooted servo.
      reset_phase_ = ResetPhase::kNone;
      for (std::size_t m = 0; m < kNumMotors; ++m) {
        Motor& mo = motors_[m];
        if (!mo.latched) continue;
        try {
          configure_servo(m, false);
        } catch (const DriverStartError& e) {
          fault_code_ = health_code::kResetFailed;
          fault_text_ = std::string("reset failed: ") + e.what();
          report(fault_text_);
          return true;
        }
        mo.latched = false;
        mo.hw_error = 0;
        mo.need_hw_read = false;
        mo.consecutive_errors = 0;
      }
      fault_code_ = 0;
      fault_text_.clear();
      report("reset complete: servos rebooted and reconfigured");
      set_state(have_cmd_ ? DriverState::kOk : DriverState::kStarting, now);
      apply_command_targets();
      return true;
    }
  }
  return false;
}

const char* HandDriver::optional_transaction(Clock::time_point now) {
  if (rearm_watchdog_) {
    rearm_watchdog_ = false;
    std::vector<std::pair<std::uint8_t, std::int64_t>> zero, arm;
    for (std::uint8_t id : reachable_ids()) {
      zero.emplace_back(id, 0);
      arm.emplace_back(id, watchdog_raw_);
    }
    bus_.sync_write(x::kBusWatchdog, zero);
    bus_.sync_write(x::kBusWatchdog, arm);
    return "watchdog re-arm";
  }
  if (reset_requested_ || reset_phase_ != ResetPhase::kNone) {
    reset_step(now);
    return "reset";
  }
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    if (motors_[m].need_hw_read && !motors_[m].rebooting) {
      read_hw_error(m);
      return "hardware error read";
    }
  }
  std::vector<std::pair<std::uint8_t, std::int64_t>> items;
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    const Motor& mo = motors_[m];
    if (mo.want_torque && !mo.written_torque && !mo.latched && !mo.rebooting && mo.written_current == mo.current_raw) {
      items.emplace_back(cfg_.motors[m].id, 1);
    }
  }
  if (!items.empty()) {
    if (bus_.sync_write(x::kTorqueEnable, items)) {
      for (auto& [id, v] : items) motors_[static_cast<std::size_t>(motor_of(id))].written_torque = true;
    }
    return "torque on";
  }
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    const Motor& mo = motors_[m];
    if (!mo.rebooting && mo.written_current != mo.current_raw) items.emplace_back(cfg_.motors[m].id, mo.current_raw);
  }
  if (!items.empty()) {
    if (bus_.sync_write(x::kGoalCurrent, items)) {
      for (auto& [id, v] : items) motors_[static_cast<std::size_t>(motor_of(id))].written_current = static_cast<std::int16_t>(v);
    }
    return "goal current";
  }
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    const Motor& mo = motors_[m];
    if (!mo.rebooting && mo.written_profile != static_cast<std::int64_t>(mo.profile_raw)) {
      items.emplace_back(cfg_.motors[m].id, mo.profile_raw);
    }
  }
  if (!items.empty()) {
    if (bus_.sync_write(x::kProfileVelocity, items)) {
      for (auto& [id, v] : items) motors_[static_cast<std::size_t>(motor_of(id))].written_profile = v;
    }
    return "profile velocity";
  }
  if (cycle_count_ % cfg_.housekeeping_period_cycles == 0) {
    housekeeping();
    return "housekeeping";
  }
  return "";
}

const StatusOut& HandDriver::cycle(Clock::time_point now) {
  const auto t_start = Clock::now();
  ++cycle_count_;

  // Command freshness and the stale policy.
  const bool stale = !have_cmd_ || now - last_cmd_time_ > std::chrono::duration<double>(cfg_.command_timeout_s);
  const DriverState st = status_.state;
  if (st != DriverState::kFault) {
    if (have_cmd_ && stale && (st == DriverState::kOk || st == DriverState::kStarting)) {
      const double age = ms(now - last_cmd_time_);
      if (cfg_.stale_policy == StalePolicy::kHold) {
        report("no HAND_COMMAND for " + fmt(age) + " ms: holding last goals");
        set_state(DriverState::kStaleHold, now);
      } else {
        report("no HAND_COMMAND for " + fmt(age) + " ms: torque off");
        set_state(DriverState::kTorqueOff, now);
        for (auto& mo : motors_) mo.want_torque = false;
      }
    } else if (have_cmd_ && !stale && st != DriverState::kOk) {
      set_state(DriverState::kOk, now);
      apply_command_targets();
    }
  }

  // A gap long enough for the servos' watchdog to have fired (the process was stalled).
  if (cycled_ && now - last_cycle_time_ > std::chrono::duration<double>(0.8 * cfg_.bus_watchdog_s)) {
    report("bus cycle gap of " + fmt(ms(now - last_cycle_time_)) + " ms (watchdog " +
           fmt(cfg_.bus_watchdog_s * 1000.0, 0) + " ms): re-arming the servo watchdog");
    rearm_watchdog_ = true;
  }
  cycled_ = true;
  last_cycle_time_ = now;

  // 1. Torque off where due: never deferred.
  std::vector<std::pair<std::uint8_t, std::int64_t>> off;
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    Motor& mo = motors_[m];
    if (mo.written_torque && (!mo.want_torque || mo.latched) && !mo.rebooting) off.emplace_back(cfg_.motors[m].id, 0);
  }
  if (!off.empty() && bus_.sync_write(x::kTorqueEnable, off)) {
    for (auto& [id, v] : off) motors_[static_cast<std::size_t>(motor_of(id))].written_torque = false;
  }

  // 2. Goals.
  std::vector<std::pair<std::uint8_t, std::int64_t>> goals;
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    if (!motors_[m].rebooting) goals.emplace_back(cfg_.motors[m].id, motors_[m].goal_ticks);
  }
  bus_.sync_write(x::kGoalPosition, goals);

  // 3. One optional transaction.
  info_.optional_op = optional_transaction(now);

  // 4. Present state.
  const std::vector<std::uint8_t> ids = reachable_ids();
  const std::vector<Reply> replies = bus_.sync_read(kPresentBlockAddress, kPresentBlockLength, ids);
  for (const Reply& r : replies) {
    const int mi = motor_of(r.id);
    if (mi < 0) continue;
    const auto m = static_cast<std::size_t>(mi);
    Motor& mo = motors_[m];
    PresentSample s;
    if (r.ok && decode_present_block(r.data, s)) {
      mo.sample = s;
      mo.have_sample = true;
      mo.consecutive_errors = 0;
      if (r.alert && !mo.latched) mo.need_hw_read = true;
    } else if (++mo.consecutive_errors >= cfg_.max_consecutive_errors && !mo.latched) {
      latch(m, health_code::kServoLost,
            "no valid reply for " + std::to_string(mo.consecutive_errors) + " cycles in a row (servo lost)");
    }
  }
  absorb_events();

  // Status.
  status_.seq = cycle_count_;
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    const MotorConfig& mc = cfg_.motors[m];
    const Motor& mo = motors_[m];
    status_.present_position[m] = mc.direction * dxl::ticks_to_rad(mo.sample.position_ticks - mc.slack_offset_ticks);
    status_.present_velocity[m] = mc.direction * dxl::velocity_raw_to_rad_s(mo.sample.velocity_raw);
    status_.present_current[m] = mc.direction * dxl::current_raw_to_amps(mo.sample.current_raw);
    status_.hardware_error[m] = mo.hw_error;
    status_.torque_enabled[m] = mo.written_torque;
  }
  status_.commands_rejected = rejected_;
  status_.commands_clamped = clamped_;
  status_.bus_errors = static_cast<std::int64_t>(bus_.counters().bus_errors());
  cycle_times_.push_back(now);
  while (!cycle_times_.empty() && now - cycle_times_.front() > std::chrono::seconds(1)) cycle_times_.pop_front();
  if (cycle_times_.size() >= 2) {
    const double span = std::chrono::duration<double>(cycle_times_.back() - cycle_times_.front()).count();
    status_.bus_rate_hz = span > 0.0 ? static_cast<double>(cycle_times_.size() - 1) / span : 0.0;
  }

  info_.wire_bytes = bus_.take_wire_bytes();
  info_.bus_time_us = dxl::wire_time_us(info_.wire_bytes, cfg_.baud);
  info_.duration_us = std::chrono::duration<double, std::micro>(Clock::now() - t_start).count();
  return status_;
}

void HandDriver::stop() {
  // Unicast writes with status, so the exit report says whether each servo really went limp.
  int confirmed = 0;
  std::string missing;
  for (std::size_t m = 0; m < kNumMotors; ++m) {
    bool ok = false;
    for (int attempt = 0; attempt < 3 && !ok; ++attempt) ok = bus_.write(cfg_.motors[m].id, x::kTorqueEnable, 0).ok;
    motors_[m].written_torque = !ok && motors_[m].written_torque;
    if (ok) {
      ++confirmed;
    } else {
      missing += " " + motor_label(cfg_.motors[m].id);
    }
  }
  absorb_events();
  report("stopped: torque off confirmed on " + std::to_string(confirmed) + "/" + std::to_string(kNumMotors) +
         " servos" + (missing.empty() ? std::string() : "; NOT confirmed:" + missing));
}

HealthOut HandDriver::health(Clock::time_point now) const {
  if (status_.state == DriverState::kFault) return {kSevFault, fault_code_, fault_text_};
  if (status_.state == DriverState::kTorqueOff) {
    return {kSevWarn, health_code::kStaleTorqueOff, "no HAND_COMMAND within " + fmt(cfg_.command_timeout_s * 1000.0, 0) + " ms: torque off"};
  }
  if (status_.state == DriverState::kStaleHold) {
    return {kSevWarn, health_code::kStaleHold, "no HAND_COMMAND within " + fmt(cfg_.command_timeout_s * 1000.0, 0) + " ms: holding last goals"};
  }
  std::size_t recent = 0;
  std::string last;
  for (const auto& [t, text] : recent_faults_) {
    if (now - t <= std::chrono::seconds(1)) {
      ++recent;
      last = text;
    }
  }
  if (recent > 0) return {kSevWarn, health_code::kBusFaults, std::to_string(recent) + " bus faults in 1 s; last: " + last};
  if (status_.state == DriverState::kStarting) return {kSevOk, health_code::kOk, "waiting for HAND_COMMAND (torque off)"};
  return {kSevOk, health_code::kOk, "ok"};
}

}  // namespace fg::hw_driver
