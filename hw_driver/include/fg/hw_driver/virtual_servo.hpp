// One simulated XM430-W350 servo: its control table, instruction handling with the firmware's access
// rules, the bus watchdog, hardware-error shutdown and reboot. No I/O: VirtualServoBus feeds it packets and
// a clock, and connects it to a ServoPlant motor.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "fg/hw_driver/dxl/control_table.hpp"
#include "fg/hw_driver/dxl/packet.hpp"
#include "fg/hw_driver/servo_plant.hpp"

namespace fg::hw_driver {

class VirtualServo {
 public:
  explicit VirtualServo(std::uint8_t id);

  std::uint8_t id() const { return table_[dxl::xm430::kId.address]; }

  // A unicast or broadcast instruction (not sync read/write) at time `now_s`; returns the status packet
  // to send, if the firmware would send one.
  std::optional<dxl::Packet> handle(const dxl::Packet& instr, double now_s);
  // The parts of a sync write or sync read that concern this servo.
  void sync_write(std::uint16_t address, const std::uint8_t* data, std::size_t n, double now_s);
  std::optional<dxl::Packet> sync_read(std::uint16_t address, std::uint16_t length, double now_s);
  // Any packet heard that addresses this servo resets its bus watchdog.
  void heard(double now_s) { last_heard_s_ = now_s; }

  // Pushes the drive to `plant` motor `motor`, and after the plant moved, reads its state into the table.
  void push_drive(ServoPlant& plant, std::size_t motor) const;
  void pull_state(const ServoPlant& plant, std::size_t motor, double now_s);

  // Fault injection: sets Hardware Error Status bits; bits in Shutdown (63) also turn the torque off.
  void raise_hardware_error(std::uint8_t bits);

  bool rebooting(double now_s) const { return now_s < reboot_until_s_; }
  double reboot_time_s = 0.05;

  // Register access for tests and tools (raw little-endian value).
  std::int64_t reg(const dxl::Register& r) const;
  void set_reg(const dxl::Register& r, std::int64_t value);
  bool watchdog_tripped() const { return watchdog_tripped_; }

 private:
  std::uint8_t error_byte(std::uint8_t number) const;
  // Applies a write after the firmware's checks; returns the status error number.
  std::uint8_t write(std::uint16_t address, const std::uint8_t* data, std::size_t n);
  void check_watchdog(double now_s);
  void reset_ram();

  std::array<std::uint8_t, dxl::xm430::kTableSize> table_{};
  double last_heard_s_ = 0.0;
  double reboot_until_s_ = -1.0;
  bool watchdog_tripped_ = false;
};

}  // namespace fg::hw_driver
