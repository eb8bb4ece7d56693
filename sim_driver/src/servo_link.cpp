#include "fg/sim/servo_link.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "fg/hw_driver/dxl/control_table.hpp"

namespace fg::sim {

namespace x = hw_driver::dxl::xm430;

ServoMounts mounts_from_config(const hw_driver::HwDriverConfig& config) {
  ServoMounts m{};
  for (int i = 0; i < kNumMotors; ++i) {
    const auto& mc = config.motors[static_cast<std::size_t>(i)];
    m[i].id = mc.id;
    m[i].offset_ticks = mc.slack_offset_ticks;
    m[i].direction = mc.direction;
  }
  return m;
}

ServoGoal goal_from_drive(const hw_driver::MotorDrive& drive, const ServoMount& mount, const MotorRange& range) {
  ServoGoal g;
  g.position = mount.direction * (drive.goal_position_rad - mount.offset_ticks * x::kRadPerTick);
  g.current_limit = std::clamp(drive.goal_current_a, x::kAmpsPerCurrentUnit, range.max_current);
  g.profile_velocity =
      drive.profile_velocity_rad_s > 0.0 ? std::min(drive.profile_velocity_rad_s, range.max_speed) : range.max_speed;
  g.torque_enable = drive.torque_enabled;
  return g;
}

hw_driver::MotorState state_from_reading(const ServoReading& reading, const ServoMount& mount) {
  hw_driver::MotorState s;
  s.position_rad = mount.offset_ticks * x::kRadPerTick + mount.direction * reading.position;
  s.velocity_rad_s = mount.direction * reading.velocity;
  s.current_a = mount.direction * reading.current;
  return s;
}

std::vector<std::string> config_disagreements(const hw_driver::HwDriverConfig& config, const MotorLimits& limits) {
  std::vector<std::string> out;
  auto check = [&out](int motor, const char* what, double config_value, double sim_value) {
    if (std::abs(config_value - sim_value) > 1e-9) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "motor %d (%s) %s: hw_driver config %.4g, simulated motor %.4g", motor,
                    motor_name(motor), what, config_value, sim_value);
      out.emplace_back(buf);
    }
  };
  for (int i = 0; i < kNumMotors; ++i) {
    const auto& mc = config.motors[static_cast<std::size_t>(i)];
    const MotorRange& r = limits.motor[static_cast<std::size_t>(i)];
    check(i, "min_rad", mc.min_rad, r.min_position);
    check(i, "max_rad", mc.max_rad, r.max_position);
    check(i, "default_current_a", mc.default_current_a, r.default_current);
    check(i, "current_limit_a", mc.current_limit_a, r.max_current);
    check(i, "default_profile_velocity_rad_s", mc.default_profile_velocity_rad_s, r.default_speed);
    check(i, "max_profile_velocity_rad_s", mc.max_profile_velocity_rad_s, r.max_speed);
  }
  return out;
}

PtyServoLink::PtyServoLink(const PtyServoLinkOptions& options, const HandSim& sim)
    : options_(options), plant_(std::make_shared<hw_driver::MailboxPlant>(kNumMotors)) {
  // The present registers must hold the simulated positions before the first instruction is answered.
  report(sim.read_servos());
  hw_driver::VirtualBusOptions bo;
  bo.ids.clear();
  for (const auto& m : options_.mounts) bo.ids.push_back(m.id);
  bo.baud = options_.baud;
  bus_ = std::make_unique<hw_driver::VirtualServoBus>(bo, plant_);
  if (!options_.link_path.empty()) {
    struct stat st {};
    if (::lstat(options_.link_path.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        throw std::runtime_error("servo link " + options_.link_path + " exists and is not a symlink");
      }
      ::unlink(options_.link_path.c_str());  // a stale link from an earlier run
    }
    if (::symlink(bus_->device_path().c_str(), options_.link_path.c_str()) != 0) {
      throw std::runtime_error("cannot make the servo link " + options_.link_path + ": " + std::strerror(errno));
    }
    linked_ = true;
  }
}

PtyServoLink::~PtyServoLink() {
  bus_.reset();
  if (linked_) ::unlink(options_.link_path.c_str());
}

HandGoals PtyServoLink::goals() {
  const std::vector<hw_driver::MotorDrive> drives = plant_->drives();
  HandGoals g{};
  for (int i = 0; i < kNumMotors; ++i) {
    g[i] = goal_from_drive(drives[static_cast<std::size_t>(i)], options_.mounts[i], options_.limits.motor[i]);
  }
  return g;
}

void PtyServoLink::report(const std::array<ServoReading, kNumMotors>& readings) {
  std::vector<hw_driver::MotorState> states(kNumMotors);
  for (int i = 0; i < kNumMotors; ++i) states[static_cast<std::size_t>(i)] = state_from_reading(readings[i], options_.mounts[i]);
  plant_->publish(states);
}

int64_t PtyServoLink::traffic() const { return static_cast<int64_t>(bus_->stats().instructions); }

}  // namespace fg::sim
