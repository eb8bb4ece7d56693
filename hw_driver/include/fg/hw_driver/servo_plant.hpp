// The physical side of a virtual servo: what the motor shaft does given what the servo's firmware asks.
// The virtual servo bus owns the protocol (control table, status packets, watchdog, faults) and talks to a
// ServoPlant for motion. FirstOrderPlant below is the test plant; sim_driver can implement this interface
// with the MuJoCo hand's four motors so the whole stack runs through the real protocol path.
#pragma once

#include <cstddef>
#include <mutex>
#include <vector>

namespace fg::hw_driver {

// What the servo firmware drives the motor with (SI units, servo shaft frame: ticks * 2*pi/4096).
struct MotorDrive {
  bool torque_enabled = false;
  double goal_position_rad = 0.0;
  double goal_current_a = 0.0;           // current cap of current-based position mode, >= 0
  double profile_velocity_rad_s = 0.0;   // 0 = unlimited
};

// What the servo's sensors read (same frame).
struct MotorState {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double current_a = 0.0;
};

class ServoPlant {
 public:
  virtual ~ServoPlant() = default;
  virtual std::size_t num_motors() const = 0;
  // Called by the bus thread; implementations shared with another thread must lock.
  virtual void set_drive(std::size_t motor, const MotorDrive& drive) = 0;
  virtual MotorState state(std::size_t motor) const = 0;
  // Advances the plant by `dt_s` of wall time. A plant stepped elsewhere (MuJoCo in lockstep) ignores it.
  virtual void advance(double dt_s) = 0;
};

// Each motor: a position servo with a first-order lag, speed capped by the profile velocity and a
// maximum speed, current proportional to the position error and capped by the goal current. An optional
// stall position per motor models a tendon closing on an object: the shaft cannot pass it, and the
// current rises to the cap, as a grasp under current-based position control does.
class FirstOrderPlant : public ServoPlant {
 public:
  struct Params {
    double time_constant_s = 0.03;
    double max_speed_rad_s = 4.8;       // XM430-W350 no-load speed at 12 V, about 46 rpm
    double amps_per_rad = 2.0;          // current per rad of position error below the cap
  };
  FirstOrderPlant(std::size_t motors, Params params);
  explicit FirstOrderPlant(std::size_t motors) : FirstOrderPlant(motors, Params{}) {}

  std::size_t num_motors() const override { return drive_.size(); }
  void set_drive(std::size_t motor, const MotorDrive& drive) override;
  MotorState state(std::size_t motor) const override;
  void advance(double dt_s) override;

  // Blocks the shaft of `motor` from moving above `position_rad` (NaN removes the stop).
  void set_stall_position(std::size_t motor, double position_rad);
  void set_position(std::size_t motor, double position_rad);

 private:
  Params params_;
  mutable std::mutex mutex_;
  std::vector<MotorDrive> drive_;
  std::vector<MotorState> state_;
  std::vector<double> stall_;
};

// A plant stepped by someone else (sim_driver's MuJoCo loop): the virtual bus thread leaves the servos'
// drives here and reads back the motor states the owner last published. advance() does nothing, so the
// owner's clock (real or lockstep) alone decides the physics. Thread-safe.
class MailboxPlant : public ServoPlant {
 public:
  explicit MailboxPlant(std::size_t motors) : drive_(motors), state_(motors) {}
  std::size_t num_motors() const override { return drive_.size(); }
  void set_drive(std::size_t motor, const MotorDrive& drive) override;
  MotorState state(std::size_t motor) const override;
  void advance(double /*dt_s*/) override {}

  // The owner's side: what the servos ask for now, and what the motors did.
  std::vector<MotorDrive> drives() const;
  void publish(const std::vector<MotorState>& states);

 private:
  mutable std::mutex mutex_;
  std::vector<MotorDrive> drive_;
  std::vector<MotorState> state_;
};

}  // namespace fg::hw_driver
