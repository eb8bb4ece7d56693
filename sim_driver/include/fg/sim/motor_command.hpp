// Motor-level commands as the driver's servo bus takes them, and the filter every incoming command goes
// through: non-finite values and out-of-order sequence numbers are rejected (the command is dropped
// whole), goals, current limits and speeds outside a motor's range are clamped, and both are counted,
// like a Dynamixel that refuses or limits a register write.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "fg/sim/servo.hpp"

namespace fg::sim {

inline constexpr int kNumMotors = 4;
// hand_command_t order.
inline constexpr int kMotorRotaryPair = 0;
inline constexpr int kMotorFinger3 = 1;
inline constexpr int kMotorFinger4 = 2;
inline constexpr int kMotorPalm = 3;
const char* motor_name(int motor);

struct MotorRange {
  double min_position = 0.0;      // rad
  double max_position = 0.0;      // rad
  double default_current = 1.0;   // A, used when a command asks for 0 (driver default)
  double max_current = 3.21;      // A
  double default_speed = 3.0;     // rad/s, used when a command asks for 0
  double max_speed = 4.82;        // rad/s
};

// Ranges of the Model Q's four motors. Tendon spools: 0 = tendon just taut with the finger at rest;
// full flexion of both joints needs about 2.15 rad; a little negative travel lets the tendon go slack.
// Palm: +-55 deg (110 deg of travel), just inside the joint's hard stops.
struct MotorLimits {
  std::array<MotorRange, kNumMotors> motor{{
      {-0.3, 2.3, 0.78, 3.21, 3.0, 4.82},   // rotary pair: 0.78 A = 100 N of differential tension
      {-0.3, 2.3, 0.70, 3.21, 3.0, 4.82},   // finger 3: 0.70 A = 90 N of tendon tension
      {-0.3, 2.3, 0.70, 3.21, 3.0, 4.82},   // finger 4
      {-0.9425, 0.9425, 1.69, 3.21, 2.0, 4.82},  // palm: 1.69 A = 3 N m
  }};
};

// A hand command after transport decoding (hand_command_t fields).
struct RawHandCommand {
  int64_t utime = 0;
  int64_t seq = 0;
  std::array<double, kNumMotors> goal_position{};
  std::array<bool, kNumMotors> torque_enable{};
  std::array<double, kNumMotors> current_limit{};
  std::array<double, kNumMotors> profile_velocity{};
};

using HandGoals = std::array<ServoGoal, kNumMotors>;

class CommandFilter {
 public:
  explicit CommandFilter(MotorLimits limits = {});

  enum class Verdict { kAccepted, kClamped, kRejected };
  // Validates `cmd`; on acceptance writes the goals to *out. `why` gets the reason for a reject or clamp.
  Verdict apply(const RawHandCommand& cmd, HandGoals* out, std::string* why = nullptr);

  // Counts a command rejected before it reached the filter (e.g. by the transport's decoder).
  void count_external_reject() { ++rejected_; }

  int64_t accepted() const { return accepted_; }
  int64_t rejected() const { return rejected_; }
  // Commands in which at least one value was clamped.
  int64_t clamped() const { return clamped_; }
  int64_t last_seq() const { return last_seq_; }
  const MotorLimits& limits() const { return limits_; }
  // The goals a servo bus holds at power-up: every motor at its zero, torque on, default limits.
  HandGoals initial_goals() const;

 private:
  MotorLimits limits_;
  int64_t accepted_ = 0;
  int64_t rejected_ = 0;
  int64_t clamped_ = 0;
  int64_t last_seq_ = -1;
};

}  // namespace fg::sim
