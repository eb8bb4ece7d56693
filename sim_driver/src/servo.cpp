#include "fg/sim/servo.hpp"

#include <algorithm>
#include <cmath>

namespace fg::sim {

namespace {
double quantise(double value, double lsb) { return std::round(value / lsb) * lsb; }
}  // namespace

Xm430Servo::Xm430Servo(const ServoParams& params) : params_(params) {}

void Xm430Servo::set_goal(const ServoGoal& goal) { goal_ = goal; }

void Xm430Servo::reset(double angle) {
  angle_ = angle;
  velocity_ = 0.0;
  reference_ = angle;
  ref_velocity_ = 0.0;
  torque_ = 0.0;
  tendon_torque_ = 0.0;
}

double Xm430Servo::advance_profile(double dt) {
  if (!goal_.torque_enable) {
    // A limp servo's profile follows the shaft so that re-enabling does not jump.
    reference_ = angle_;
    ref_velocity_ = 0.0;
    was_enabled_ = false;
    return reference_;
  }
  if (!was_enabled_) {
    reference_ = angle_;
    was_enabled_ = true;
  }
  // Velocity-limited profile toward the goal (the XM430's velocity profile with no acceleration limit).
  const double v_max = std::clamp(goal_.profile_velocity, 1e-6, params_.max_speed);
  const double error = goal_.position - reference_;
  const double step = std::clamp(error, -v_max * dt, v_max * dt);
  reference_ += step;
  ref_velocity_ = (std::abs(error) > v_max * dt) ? std::copysign(v_max, error) : 0.0;
  return reference_;
}

double Xm430Servo::loop_torque(double angle, double velocity) {
  if (!goal_.torque_enable) return 0.0;
  double tau = params_.kp * (reference_ - angle) + params_.kd * (ref_velocity_ - velocity);
  const double current_cap =
      params_.torque_constant * std::clamp(goal_.current_limit, 0.0, params_.max_current);
  tau = std::clamp(tau, -current_cap, current_cap);
  // Supply voltage: the torque-speed line of a DC motor at 12 V.
  const double slope = params_.stall_torque / params_.no_load_speed;
  const double tau_hi = params_.stall_torque - slope * velocity;
  const double tau_lo = -params_.stall_torque - slope * velocity;
  tau = std::clamp(tau, std::min(tau_lo, tau_hi), std::max(tau_lo, tau_hi));
  return tau;
}

double Xm430Servo::step_spool(double dt, double load_angle, double load_velocity) {
  advance_profile(dt);
  torque_ = loop_torque(angle_, velocity_);
  // Pull-only elastic tendon: it transmits tension only while the spool has wound in more cable than the
  // finger's pose implies; a slack tendon transmits nothing (the motor can unwind freely).
  const double stretch = angle_ - load_angle;
  double tension = 0.0;
  if (stretch > 0.0) {
    tension = params_.tendon_stiffness * stretch +
              params_.tendon_damping * (velocity_ - load_velocity);
    tension = std::max(0.0, tension);
  }
  tendon_torque_ = tension;
  const double accel =
      (torque_ - tension - params_.viscous_friction * velocity_) / params_.rotor_inertia;
  // Semi-implicit Euler, like MuJoCo's integrator.
  velocity_ += dt * accel;
  angle_ += dt * velocity_;
  return tension;
}

double Xm430Servo::direct_torque(double dt, double shaft_angle, double shaft_velocity) {
  angle_ = shaft_angle;
  velocity_ = shaft_velocity;
  advance_profile(dt);
  torque_ = loop_torque(angle_, velocity_);
  tendon_torque_ = 0.0;
  return torque_ - params_.viscous_friction * velocity_;
}

ServoReading Xm430Servo::read() const {
  ServoReading r;
  r.position = quantise(angle_, params_.position_lsb);
  r.velocity = quantise(velocity_, params_.velocity_lsb);
  r.current = quantise(torque_ / params_.torque_constant, params_.current_lsb);
  r.torque_enabled = goal_.torque_enable;
  return r;
}

}  // namespace fg::sim
