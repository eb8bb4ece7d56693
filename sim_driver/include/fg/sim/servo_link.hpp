// The simulated hand's four motors as Dynamixel XM430 servos on a pseudo-terminal (sim_driver
// --servo-bus pty), so hw_driver drives the MuJoCo hand through the real Protocol 2.0 path.
// fg_dxl_virtual's VirtualServoBus answers the protocol on the pty (its own thread, control table, bus
// watchdog, wire timing); its plant is a MailboxPlant: what each servo's firmware asks of its motor (goal
// position, current cap, profile velocity, torque) becomes a HandSim servo goal before each physics
// advance, and HandSim's servo readings become the servos' present registers after it. The mailbox (it
// locks) is all the bus thread and the physics thread share.
//
// Frames. HandSim's motor angles are in the command frame (0 = tendon just taut / palm centred); a servo
// reports absolute encoder ticks. A mounting says where that zero sits on each servo and which way it
// turns, which is what hw_driver's slack_offset_ticks and direction describe:
//   servo shaft angle = offset_ticks * 2 pi / 4096 + direction * motor angle
// (velocity and current: times direction). An hw_driver run with the same configuration file therefore
// reports exactly HandSim's readings, in the same units as sim_driver's own HAND_STATUS.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fg/hw_driver/config.hpp"
#include "fg/hw_driver/servo_plant.hpp"
#include "fg/hw_driver/virtual_servo_bus.hpp"
#include "fg/sim/driver_node.hpp"
#include "fg/sim/hand_sim.hpp"
#include "fg/sim/motor_command.hpp"

namespace fg::sim {

struct ServoMount {
  std::uint8_t id = 1;               // Dynamixel ID
  std::int32_t offset_ticks = 2048;  // encoder ticks at motor angle 0
  int direction = 1;                 // +1 or -1: ticks per motor rad sign
};
using ServoMounts = std::array<ServoMount, kNumMotors>;

// The mountings an hw_driver configuration describes (IDs, slack offsets, directions).
ServoMounts mounts_from_config(const hw_driver::HwDriverConfig& config);

// One motor's drive from its servo's firmware, as a HandSim goal: position in the motor frame, current
// cap at least one current unit (a zero Goal Current makes a real XM430 limp; HandSim needs > 0), profile
// velocity 0 = the servo's unlimited = the motor's maximum speed.
ServoGoal goal_from_drive(const hw_driver::MotorDrive& drive, const ServoMount& mount, const MotorRange& range);
// What the servo's sensors read, from HandSim's reading of the motor.
hw_driver::MotorState state_from_reading(const ServoReading& reading, const ServoMount& mount);

// Where an hw_driver configuration's per-motor ranges and defaults differ from the simulated motors'
// (goal range, default and largest current, default and largest speed); empty when they agree, so a
// command means the same through hw_driver as through sim_driver's own HAND_COMMAND.
std::vector<std::string> config_disagreements(const hw_driver::HwDriverConfig& config, const MotorLimits& limits);

struct PtyServoLinkOptions {
  ServoMounts mounts;
  int baud = 1000000;      // bit/s of the emulated bus (wire timing of replies); hw_driver's baud
  std::string link_path;   // if set, a symlink to the pty made here (a stale symlink is replaced)
  MotorLimits limits;      // the simulated motors' limits (speed and current caps)
};

class PtyServoLink : public MotorLink {
 public:
  // Opens the pty and starts the bus thread; the servos' present registers start at `sim`'s readings.
  // Throws std::runtime_error when the pty or the symlink cannot be made.
  PtyServoLink(const PtyServoLinkOptions& options, const HandSim& sim);
  ~PtyServoLink() override;  // stops the bus, removes the symlink
  PtyServoLink(const PtyServoLink&) = delete;
  PtyServoLink& operator=(const PtyServoLink&) = delete;

  const std::string& device_path() const { return bus_->device_path(); }
  const std::string& link_path() const { return options_.link_path; }

  HandGoals goals() override;
  void report(const std::array<ServoReading, kNumMotors>& readings) override;
  int64_t traffic() const override;
  hw_driver::VirtualBusStats stats() const { return bus_->stats(); }

 private:
  PtyServoLinkOptions options_;
  std::shared_ptr<hw_driver::MailboxPlant> plant_;
  std::unique_ptr<hw_driver::VirtualServoBus> bus_;
  bool linked_ = false;
};

}  // namespace fg::sim
