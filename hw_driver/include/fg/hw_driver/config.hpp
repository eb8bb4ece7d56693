// Configuration of the hardware driver: a plain struct with its defaults written in it, loadable from a
// JSON file (hw_driver/config/model_q.json is the reference). Per-motor entries are a JSON array, which is
// why this is not a flat fg::ConfigBinder; the process still lets flags override port, baud and IDs.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace fg::hw_driver {

constexpr std::size_t kNumMotors = 4;  // hand_command_t order: rotary pair, finger 3, finger 4, palm

class HwConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MotorConfig {
  std::string name;
  std::uint8_t id = 1;                          // Dynamixel ID, 0..252
  double min_rad = 0.0;                         // goal range in the command frame, rad of shaft
  double max_rad = 3.0;
  std::int32_t slack_offset_ticks = 2048;       // servo ticks at command 0 (tendon just slack / palm centred)
  int direction = 1;                            // +1 or -1: servo ticks per command rad sign
  double current_limit_a = 1.5;                 // hard cap on goal current, A (also Current Limit, 38)
  double default_current_a = 0.6;               // goal current when a command asks 0, A
  double default_profile_velocity_rad_s = 3.0;  // when a command asks 0, rad/s
  double max_profile_velocity_rad_s = 4.5;      // cap, rad/s
};

enum class StalePolicy { kHold, kTorqueOff };

struct HwDriverConfig {
  std::string port = "/dev/ttyUSB0";
  int baud = 1000000;                       // bit/s; the servos must be set to the same rate
  double rate_hz = 200.0;                   // bus cycle and HAND_STATUS rate, Hz
  double command_timeout_s = 0.1;           // no valid HAND_COMMAND for this long -> stale policy, s
  StalePolicy stale_policy = StalePolicy::kHold;
  double bus_watchdog_s = 0.1;              // servo Bus Watchdog (98), rounded up to 20 ms units, s
  double reply_timeout_margin_s = 0.002;    // added to the expected reply time of a transaction, s
  int max_consecutive_errors = 20;          // failed cycles in a row before a servo is declared lost
  int return_delay_us = 0;                  // Return Delay Time written at start-up if different, us
  bool configure_eeprom = true;             // write operating mode, current limit, return delay if needed
  int housekeeping_period_cycles = 5;       // one servo's torque/error registers read every N cycles
  double reset_timeout_s = 1.0;             // a reboot that does not answer a ping by then fails, s
  std::array<MotorConfig, kNumMotors> motors = default_motors();

  static std::array<MotorConfig, kNumMotors> default_motors();
};

// Throws HwConfigError naming the offending key (unknown keys are errors, to catch typos).
HwDriverConfig config_from_json(const nlohmann::json& j);
HwDriverConfig load_config(const std::string& path);
nlohmann::json config_to_json(const HwDriverConfig& c);
// Cross-field checks (ranges ordered, unique IDs, limits positive, rate achievable); throws HwConfigError.
void validate(const HwDriverConfig& c);

}  // namespace fg::hw_driver
