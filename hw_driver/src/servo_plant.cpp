#include "fg/hw_driver/servo_plant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fg::hw_driver {

FirstOrderPlant::FirstOrderPlant(std::size_t motors, Params params)
    : params_(params), drive_(motors), state_(motors), stall_(motors, std::numeric_limits<double>::quiet_NaN()) {
  if (!(params_.time_constant_s > 0.0)) throw std::invalid_argument("FirstOrderPlant: time constant must be > 0");
}

void FirstOrderPlant::set_drive(std::size_t motor, const MotorDrive& drive) {
  std::lock_guard<std::mutex> lock(mutex_);
  drive_.at(motor) = drive;
}

MotorState FirstOrderPlant::state(std::size_t motor) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_.at(motor);
}

void FirstOrderPlant::set_stall_position(std::size_t motor, double position_rad) {
  std::lock_guard<std::mutex> lock(mutex_);
  stall_.at(motor) = position_rad;
}

void FirstOrderPlant::set_position(std::size_t motor, double position_rad) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.at(motor).position_rad = position_rad;
}

void FirstOrderPlant::advance(double dt_s) {
  if (!(dt_s > 0.0)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t m = 0; m < drive_.size(); ++m) {
    const MotorDrive& d = drive_[m];
    MotorState& s = state_[m];
    if (!d.torque_enabled) {
      s.velocity_rad_s = 0.0;
      s.current_a = 0.0;
      continue;
    }
    const double error = d.goal_position_rad - s.position_rad;
    double speed_cap = params_.max_speed_rad_s;
    if (d.profile_velocity_rad_s > 0.0) speed_cap = std::min(speed_cap, d.profile_velocity_rad_s);
    const double v = std::clamp(error / params_.time_constant_s, -speed_cap, speed_cap);
    double next = s.position_rad + v * dt_s;
    // Do not overshoot the goal within one step.
    if ((error > 0.0 && next > d.goal_position_rad) || (error < 0.0 && next < d.goal_position_rad)) {
      next = d.goal_position_rad;
    }
    const double cap = std::max(0.0, d.goal_current_a);
    double current = std::clamp(params_.amps_per_rad * error, -cap, cap);
    if (!std::isnan(stall_[m]) && next > stall_[m] && next > s.position_rad) {
      // Blocked: the shaft stops at the contact and the current saturates, as a tendon on an object does.
      next = std::max(s.position_rad, stall_[m]);
      current = error > 0.0 ? cap : current;
    }
    s.velocity_rad_s = (next - s.position_rad) / dt_s;
    s.position_rad = next;
    s.current_a = current;
  }
}

void MailboxPlant::set_drive(std::size_t motor, const MotorDrive& drive) {
  std::lock_guard<std::mutex> lock(mutex_);
  drive_.at(motor) = drive;
}

MotorState MailboxPlant::state(std::size_t motor) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_.at(motor);
}

std::vector<MotorDrive> MailboxPlant::drives() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return drive_;
}

void MailboxPlant::publish(const std::vector<MotorState>& states) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (states.size() != state_.size()) throw std::invalid_argument("MailboxPlant::publish: wrong number of motors");
  state_ = states;
}

}  // namespace fg::hw_driver
