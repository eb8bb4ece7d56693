// A Dynamixel XM430-W350-like servo in current-based position mode (operating mode 5), as a pure model:
// a velocity-limited goal profile, a PD position loop whose output current is capped by the goal current
// limit and by the supply voltage (torque-speed line), the rotor-plus-gearbox inertia, and what the servo
// reports (present position / velocity / current, quantised like the real registers).
//
// Two ways to attach it to the load:
//  - Tendon spool (fingers): the rotor is integrated here; the tendon is an elastic, pull-only cable
//    between the spool and the finger (tension when the spool has wound in more than the finger implies,
//    slack otherwise). step_spool() returns the spool torque the tendon transmits to the finger.
//  - Direct drive (palm rotary joint): the rotor IS the joint (its inertia is the joint's armature);
//    direct_torque() returns the motor torque to apply to the joint.
//
// Numbers are XM430-W350 data-sheet values at 12 V where public (stall torque 4.1 N m at 2.3 A, no-load
// speed 46 rpm, 4096 counts per turn, current unit 2.69 mA, velocity unit 0.229 rpm, current limit 1193
// units = 3.21 A); the rotor inertia and loop gains are estimates (documented in models/README.md).
#pragma once

#include <cstdint>

namespace fg::sim {

struct ServoParams {
  double torque_constant = 4.1 / 2.3;   // N m per A at the output shaft
  double stall_torque = 4.1;            // N m, supply-voltage limit at zero speed
  double no_load_speed = 4.82;          // rad/s, supply-voltage limit at zero torque
  double max_current = 3.21;            // A, largest current limit the register accepts
  double max_speed = 4.82;              // rad/s, largest profile velocity accepted
  double rotor_inertia = 0.004;         // kg m^2, rotor and gear train reflected to the output shaft
  double viscous_friction = 0.02;       // N m s/rad, gearbox drag (also when torque is off)
  double kp = 8.0;                      // N m/rad, position loop proportional gain
  double kd = 0.35;                     // N m s/rad, position loop derivative gain
  double position_lsb = 6.283185307179586 / 4096.0;  // rad per encoder count
  double velocity_lsb = 0.229 * 6.283185307179586 / 60.0;  // rad/s per velocity unit
  double current_lsb = 0.00269;         // A per current unit
  // Tendon between spool and finger (spool-angle units): stiffness and damping of the stretched cable.
  double tendon_stiffness = 10.0;       // N m/rad at the spool (= k_linear * r_spool^2)
  double tendon_damping = 0.004;        // N m s/rad at the spool
};

// What the controller sets (one motor's share of a hand command), already validated and clamped.
struct ServoGoal {
  double position = 0.0;        // rad
  double current_limit = 1.0;   // A, > 0
  double profile_velocity = 3.0;  // rad/s, > 0
  bool torque_enable = true;
};

// What the servo reports on the bus.
struct ServoReading {
  double position = 0.0;   // rad, quantised to encoder counts
  double velocity = 0.0;   // rad/s, quantised to velocity units
  double current = 0.0;    // A, quantised to current units, signed (positive = positive torque)
  bool torque_enabled = false;
};

class Xm430Servo {
 public:
  explicit Xm430Servo(const ServoParams& params = {});

  void set_goal(const ServoGoal& goal);
  const ServoGoal& goal() const { return goal_; }

  // Tendon drive: advances the rotor by dt given the spool angle/velocity the finger side implies
  // (rad, rad/s) and returns the torque the tendon puts on the spool (N m, >= 0: it only pulls).
  double step_spool(double dt, double load_angle, double load_velocity);

  // Direct drive: the rotor angle/velocity are the joint's; advances the profile by dt and returns the
  // motor torque (N m) to apply to the joint.
  double direct_torque(double dt, double shaft_angle, double shaft_velocity);

  // Rotor state (spool drive) or last joint state (direct drive), exact (unquantised).
  double angle() const { return angle_; }
  double velocity() const { return velocity_; }
  double motor_torque() const { return torque_; }
  double tendon_torque() const { return tendon_torque_; }
  double reference() const { return reference_; }

  ServoReading read() const;

  // Puts the rotor (and profile) at `angle` at rest, torque state unchanged.
  void reset(double angle);

  const ServoParams& params() const { return params_; }

 private:
  double advance_profile(double dt);
  double loop_torque(double angle, double velocity);

  ServoParams params_;
  ServoGoal goal_;
  double angle_ = 0.0;
  double velocity_ = 0.0;
  double reference_ = 0.0;     // profiled position reference, rad
  double ref_velocity_ = 0.0;  // its rate, rad/s
  double torque_ = 0.0;        // motor torque last applied, N m
  double tendon_torque_ = 0.0;
  bool was_enabled_ = false;
};

}  // namespace fg::sim
