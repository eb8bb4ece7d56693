#include "fg/hw_driver/virtual_servo.hpp"

#include <cmath>

#include "fg/hw_driver/dxl/status.hpp"
#include "fg/hw_driver/dxl/units.hpp"

namespace fg::hw_driver {
namespace x = dxl::xm430;
using dxl::Packet;

namespace {

// Goal registers frozen while the bus watchdog is tripped (Goal PWM .. Goal Position).
constexpr std::uint16_t kGoalFirst = 100;
constexpr std::uint16_t kGoalEnd = 120;
// Current-based position mode accepts goals within +-256 turns.
constexpr std::int64_t kMultiTurnLimit = 1048575;

void put(std::array<std::uint8_t, x::kTableSize>& t, const dxl::Register& r, std::int64_t v) {
  const auto u = static_cast<std::uint64_t>(v);
  for (std::size_t i = 0; i < r.size; ++i) t[r.address + i] = static_cast<std::uint8_t>((u >> (8 * i)) & 0xFF);
}

}  // namespace

VirtualServo::VirtualServo(std::uint8_t id) {
  for (const auto& r : x::kRegisters) put(table_, r, r.initial);
  table_[x::kId.address] = id;
}

void VirtualServo::reset_ram() {
  for (const auto& r : x::kRegisters) {
    if (r.area == dxl::Area::kRam) put(table_, r, r.initial);
  }
  watchdog_tripped_ = false;
}

std::int64_t VirtualServo::reg(const dxl::Register& r) const {
  return r.is_signed ? dxl::get_le_signed(&table_[r.address], r.size) : dxl::get_le(&table_[r.address], r.size);
}

void VirtualServo::set_reg(const dxl::Register& r, std::int64_t value) { put(table_, r, value); }

std::uint8_t VirtualServo::error_byte(std::uint8_t number) const {
  const bool alert = table_[x::kHardwareErrorStatus.address] != 0;
  return static_cast<std::uint8_t>(number | (alert ? dxl::status_error::kAlertBit : 0));
}

void VirtualServo::raise_hardware_error(std::uint8_t bits) {
  table_[x::kHardwareErrorStatus.address] |= bits;
  if (bits & table_[x::kShutdown.address]) table_[x::kTorqueEnable.address] = 0;
}

void VirtualServo::check_watchdog(double now_s) {
  const auto wd = static_cast<std::int8_t>(table_[x::kBusWatchdog.address]);
  if (wd <= 0 || watchdog_tripped_) return;
  if (now_s - last_heard_s_ > wd * x::kSecondsPerWatchdogUnit) {
    // The firmware stops the motor where it is, flags -1 and refuses goals until 98 is written 0.
    watchdog_tripped_ = true;
    table_[x::kBusWatchdog.address] = 0xFF;
    put(table_, x::kGoalPosition, reg(x::kPresentPosition));
  }
}

std::uint8_t VirtualServo::write(std::uint16_t address, const std::uint8_t* data, std::size_t n) {
  namespace se = dxl::status_error;
  if (n == 0) return se::kDataLength;
  if (address + n > x::kTableSize) return se::kAccess;
  const bool torque_on = table_[x::kTorqueEnable.address] != 0;
  for (std::size_t i = 0; i < n; ++i) {
    const dxl::Register* r = x::register_covering(static_cast<std::uint16_t>(address + i));
    if (!r) continue;  // reserved byte: accepted, no effect
    if (r->access == dxl::Access::kRead) return se::kAccess;
    if (r->area == dxl::Area::kEeprom && torque_on) return se::kAccess;
    // A partial write of a multi-byte register is refused (the firmware needs whole values).
    if (address + i == r->address && address + n < static_cast<std::size_t>(r->address + r->size)) return se::kDataLength;
    if (i == 0 && address != r->address) return se::kDataLength;
  }
  if (watchdog_tripped_ && address < kGoalEnd && address + n > kGoalFirst) return se::kAccess;
  // Range checks on the values that matter to the hand.
  std::array<std::uint8_t, x::kTableSize> next = table_;
  for (std::size_t i = 0; i < n; ++i) next[address + i] = data[i];
  auto value_in = [&](const dxl::Register& r) {
    return r.is_signed ? dxl::get_le_signed(&next[r.address], r.size) : static_cast<std::int64_t>(dxl::get_le(&next[r.address], r.size));
  };
  auto touches = [&](const dxl::Register& r) { return address < r.address + r.size && address + n > r.address; };
  if (touches(x::kTorqueEnable)) {
    const auto te = value_in(x::kTorqueEnable);
    if (te > 1) return se::kDataRange;
    // After a shutdown the torque cannot come back until a reboot.
    if (te == 1 && (table_[x::kHardwareErrorStatus.address] & table_[x::kShutdown.address])) return se::kResultFail;
  }
  if (touches(x::kGoalCurrent)) {
    const auto gc = value_in(x::kGoalCurrent);
    if (std::llabs(gc) > reg(x::kCurrentLimit)) return se::kDataRange;
  }
  if (touches(x::kGoalPosition)) {
    const auto gp = value_in(x::kGoalPosition);
    const auto mode = table_[x::kOperatingMode.address];
    if (mode == x::kModePosition) {
      if (gp < reg(x::kMinPositionLimit) || gp > reg(x::kMaxPositionLimit)) return se::kDataRange;
    } else if (std::llabs(gp) > kMultiTurnLimit) {
      return se::kDataRange;
    }
  }
  if (touches(x::kOperatingMode)) {
    const auto m = value_in(x::kOperatingMode);
    if (m != 0 && m != 1 && m != 3 && m != 4 && m != 5 && m != 16) return se::kDataRange;
  }
  if (touches(x::kBusWatchdog) && static_cast<std::int8_t>(next[x::kBusWatchdog.address]) < 0) return se::kDataRange;
  if (touches(x::kId) && next[x::kId.address] > dxl::kMaxServoId) return se::kDataRange;
  table_ = next;
  if (touches(x::kBusWatchdog) && table_[x::kBusWatchdog.address] == 0) watchdog_tripped_ = false;
  return se::kNone;
}

std::optional<Packet> VirtualServo::handle(const Packet& in, double now_s) {
  namespace in_ = dxl::instruction;
  namespace se = dxl::status_error;
  if (rebooting(now_s)) return std::nullopt;
  check_watchdog(now_s);
  heard(now_s);
  const std::uint8_t level = table_[x::kStatusReturnLevel.address];
  const bool broadcast = in.id == dxl::kBroadcastId;
  auto reply = [&](std::uint8_t err, std::vector<std::uint8_t> data) -> std::optional<Packet> {
    return dxl::make_status(id(), error_byte(err), data);
  };
  switch (in.instruction) {
    case in_::kPing: {
      // Ping is always answered, broadcast included.
      std::vector<std::uint8_t> d;
      dxl::put_le(d, static_cast<std::uint32_t>(reg(x::kModelNumber)), 2);
      d.push_back(table_[x::kFirmwareVersion.address]);
      return reply(se::kNone, d);
    }
    case in_::kRead: {
      if (broadcast) return std::nullopt;
      if (level < 1) return std::nullopt;
      if (in.params.size() != 4) return reply(se::kDataLength, {});
      const auto addr = static_cast<std::uint16_t>(dxl::get_le(&in.params[0], 2));
      const auto len = static_cast<std::uint16_t>(dxl::get_le(&in.params[2], 2));
      if (len == 0 || addr + len > x::kTableSize) return reply(se::kAccess, {});
      return reply(se::kNone, std::vector<std::uint8_t>(table_.begin() + addr, table_.begin() + addr + len));
    }
    case in_::kWrite: {
      std::uint8_t err = se::kDataLength;
      if (in.params.size() >= 3) {
        const auto addr = static_cast<std::uint16_t>(dxl::get_le(&in.params[0], 2));
        err = write(addr, in.params.data() + 2, in.params.size() - 2);
      }
      if (broadcast || level < 2) return std::nullopt;
      return reply(err, {});
    }
    case in_::kReboot: {
      auto status = broadcast ? std::nullopt : reply(se::kNone, {});
      reset_ram();
      reboot_until_s_ = now_s + reboot_time_s;
      return status;
    }
    default:
      if (broadcast || level < 2) return std::nullopt;
      return reply(se::kInstruction, {});
  }
}

void VirtualServo::sync_write(std::uint16_t address, const std::uint8_t* data, std::size_t n, double now_s) {
  if (rebooting(now_s)) return;
  check_watchdog(now_s);
  heard(now_s);
  (void)write(address, data, n);
}

std::optional<Packet> VirtualServo::sync_read(std::uint16_t address, std::uint16_t length, double now_s) {
  if (rebooting(now_s)) return std::nullopt;
  check_watchdog(now_s);
  heard(now_s);
  if (table_[x::kStatusReturnLevel.address] < 1) return std::nullopt;
  if (length == 0 || address + length > x::kTableSize) return dxl::make_status(id(), error_byte(dxl::status_error::kAccess), {});
  return dxl::make_status(id(), error_byte(dxl::status_error::kNone),
                          std::vector<std::uint8_t>(table_.begin() + address, table_.begin() + address + length));
}

void VirtualServo::push_drive(ServoPlant& plant, std::size_t motor) const {
  MotorDrive d;
  d.torque_enabled = table_[x::kTorqueEnable.address] != 0;
  d.goal_position_rad = dxl::ticks_to_rad(static_cast<std::int32_t>(reg(x::kGoalPosition)));
  const auto mode = table_[x::kOperatingMode.address];
  const double limit_a = static_cast<double>(reg(x::kCurrentLimit)) * x::kAmpsPerCurrentUnit;
  d.goal_current_a = (mode == x::kModeCurrentBasedPosition)
                         ? std::min(limit_a, std::fabs(static_cast<double>(reg(x::kGoalCurrent))) * x::kAmpsPerCurrentUnit)
                         : limit_a;
  d.profile_velocity_rad_s = static_cast<double>(reg(x::kProfileVelocity)) * x::kRadPerSecPerVelocityUnit;
  plant.set_drive(motor, d);
}

void VirtualServo::pull_state(const ServoPlant& plant, std::size_t motor, double now_s) {
  check_watchdog(now_s);
  const MotorState s = plant.state(motor);
  put(table_, x::kPresentPosition, dxl::rad_to_ticks(s.position_rad));
  put(table_, x::kPresentVelocity, dxl::rad_s_to_velocity_raw(s.velocity_rad_s));
  put(table_, x::kPresentCurrent, dxl::amps_to_current_raw(s.current_a));
  table_[x::kMoving.address] = std::fabs(s.velocity_rad_s) > 0.05 ? 1 : 0;
  const auto tick = static_cast<std::int64_t>(std::fmod(now_s * 1000.0, 32768.0));
  put(table_, x::kRealtimeTick, tick);
}

}  // namespace fg::hw_driver
