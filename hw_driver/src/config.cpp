#include "fg/hw_driver/config.hpp"

#include <cmath>
#include <fstream>
#include <set>

#include "fg/hw_driver/dxl/control_table.hpp"
#include "fg/hw_driver/dxl/packet.hpp"
#include "fg/hw_driver/serial_port.hpp"

namespace fg::hw_driver {
namespace {

using nlohmann::json;

template <class T>
void take(const json& j, const char* key, T& out, const std::string& where) {
  if (!j.contains(key)) return;
  try {
    out = j.at(key).get<T>();
  } catch (const json::exception& e) {
    throw HwConfigError(where + "." + key + ": wrong type (" + e.what() + ")");
  }
}

void check_keys(const json& j, const std::set<std::string>& known, const std::string& where) {
  if (!j.is_object()) throw HwConfigError(where + ": expected a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!known.count(it.key())) throw HwConfigError(where + ": unknown key '" + it.key() + "'");
  }
}

MotorConfig motor_from_json(const json& j, const MotorConfig& defaults, const std::string& where) {
  check_keys(j, {"name", "id", "min_rad", "max_rad", "slack_offset_ticks", "direction", "current_limit_a",
                 "default_current_a", "default_profile_velocity_rad_s", "max_profile_velocity_rad_s"},
             where);
  MotorConfig m = defaults;
  int id = m.id;
  take(j, "name", m.name, where);
  take(j, "id", id, where);
  if (id < 0 || id > dxl::kMaxServoId) throw HwConfigError(where + ".id: " + std::to_string(id) + " not in 0..252");
  m.id = static_cast<std::uint8_t>(id);
  take(j, "min_rad", m.min_rad, where);
  take(j, "max_rad", m.max_rad, where);
  take(j, "slack_offset_ticks", m.slack_offset_ticks, where);
  take(j, "direction", m.direction, where);
  take(j, "current_limit_a", m.current_limit_a, where);
  take(j, "default_current_a", m.default_current_a, where);
  take(j, "default_profile_velocity_rad_s", m.default_profile_velocity_rad_s, where);
  take(j, "max_profile_velocity_rad_s", m.max_profile_velocity_rad_s, where);
  return m;
}

}  // namespace

std::array<MotorConfig, kNumMotors> HwDriverConfig::default_motors() {
  // The same ranges and defaults as sim_driver's MotorLimits, so swapping drivers changes nothing for the
  // controller. Tendon spools: 0 = tendon just taut at rest, ~2.15 rad = full flexion, a little negative
  // travel lets the tendon go slack. Palm: +-54 deg, inside the joint's hard stops.
  std::array<MotorConfig, kNumMotors> m;
  const char* names[kNumMotors] = {"rotary_pair", "finger_3", "finger_4", "palm"};
  const double currents[kNumMotors] = {0.78, 0.70, 0.70, 1.69};
  for (std::size_t i = 0; i < kNumMotors; ++i) {
    m[i].name = names[i];
    m[i].id = static_cast<std::uint8_t>(i + 1);
    m[i].min_rad = -0.3;
    m[i].max_rad = 2.3;
    m[i].current_limit_a = 3.21;
    m[i].default_current_a = currents[i];
    m[i].default_profile_velocity_rad_s = 3.0;
    m[i].max_profile_velocity_rad_s = 4.82;
  }
  m[3].min_rad = -0.9425;
  m[3].max_rad = 0.9425;
  m[3].default_profile_velocity_rad_s = 2.0;
  return m;
}

void validate(const HwDriverConfig& c) {
  if (c.port.empty()) throw HwConfigError("port: empty");
  if (!SerialPort::supported_baud(c.baud)) throw HwConfigError("baud: " + std::to_string(c.baud) + " not supported");
  if (!(c.rate_hz >= 1.0 && c.rate_hz <= 1000.0)) throw HwConfigError("rate_hz: must be in 1..1000 Hz");
  if (!(c.command_timeout_s > 0.0 && c.command_timeout_s <= 10.0)) throw HwConfigError("command_timeout_s: must be in (0, 10] s");
  if (!(c.bus_watchdog_s >= 0.02 && c.bus_watchdog_s <= 2.54)) throw HwConfigError("bus_watchdog_s: must be in [0.02, 2.54] s");
  if (c.bus_watchdog_s < 4.0 / c.rate_hz) throw HwConfigError("bus_watchdog_s: shorter than four bus cycles");
  if (!(c.reply_timeout_margin_s > 0.0 && c.reply_timeout_margin_s < 0.1)) throw HwConfigError("reply_timeout_margin_s: must be in (0, 0.1) s");
  if (c.max_consecutive_errors < 1) throw HwConfigError("max_consecutive_errors: must be >= 1");
  if (c.return_delay_us < 0 || c.return_delay_us > 508) throw HwConfigError("return_delay_us: must be in 0..508 us");
  if (c.housekeeping_period_cycles < 1) throw HwConfigError("housekeeping_period_cycles: must be >= 1");
  if (!(c.reset_timeout_s > 0.0)) throw HwConfigError("reset_timeout_s: must be > 0");
  std::set<int> ids;
  for (std::size_t i = 0; i < kNumMotors; ++i) {
    const MotorConfig& m = c.motors[i];
    const std::string w = "motors[" + std::to_string(i) + "] (" + m.name + ")";
    if (!ids.insert(m.id).second) throw HwConfigError(w + ": duplicate id " + std::to_string(m.id));
    if (!(std::isfinite(m.min_rad) && std::isfinite(m.max_rad) && m.min_rad < m.max_rad)) throw HwConfigError(w + ": need min_rad < max_rad");
    if (m.direction != 1 && m.direction != -1) throw HwConfigError(w + ".direction: must be 1 or -1");
    if (!(m.current_limit_a > 0.0 && m.current_limit_a <= 3.21)) throw HwConfigError(w + ".current_limit_a: must be in (0, 3.21] A (XM430 register maximum)");
    if (!(m.default_current_a > 0.0 && m.default_current_a <= m.current_limit_a)) throw HwConfigError(w + ".default_current_a: must be in (0, current_limit_a]");
    if (!(m.max_profile_velocity_rad_s > 0.0)) throw HwConfigError(w + ".max_profile_velocity_rad_s: must be > 0");
    if (!(m.default_profile_velocity_rad_s > 0.0 && m.default_profile_velocity_rad_s <= m.max_profile_velocity_rad_s)) {
      throw HwConfigError(w + ".default_profile_velocity_rad_s: must be in (0, max_profile_velocity_rad_s]");
    }
    const double span_ticks = std::max(std::fabs(m.min_rad), std::fabs(m.max_rad)) / dxl::xm430::kRadPerTick;
    if (std::fabs(m.slack_offset_ticks) + span_ticks > 1048575.0) throw HwConfigError(w + ": range exceeds +-256 turns");
  }
}

HwDriverConfig config_from_json(const json& j) {
  check_keys(j, {"port", "baud", "rate_hz", "command_timeout_s", "stale_policy", "bus_watchdog_s",
                 "reply_timeout_margin_s", "max_consecutive_errors", "return_delay_us", "configure_eeprom",
                 "housekeeping_period_cycles", "reset_timeout_s", "motors"},
             "config");
  HwDriverConfig c;
  take(j, "port", c.port, "config");
  take(j, "baud", c.baud, "config");
  take(j, "rate_hz", c.rate_hz, "config");
  take(j, "command_timeout_s", c.command_timeout_s, "config");
  std::string policy = c.stale_policy == StalePolicy::kHold ? "hold" : "torque_off";
  take(j, "stale_policy", policy, "config");
  if (policy == "hold") c.stale_policy = StalePolicy::kHold;
  else if (policy == "torque_off") c.stale_policy = StalePolicy::kTorqueOff;
  else throw HwConfigError("config.stale_policy: '" + policy + "' is not 'hold' or 'torque_off'");
  take(j, "bus_watchdog_s", c.bus_watchdog_s, "config");
  take(j, "reply_timeout_margin_s", c.reply_timeout_margin_s, "config");
  take(j, "max_consecutive_errors", c.max_consecutive_errors, "config");
  take(j, "return_delay_us", c.return_delay_us, "config");
  take(j, "configure_eeprom", c.configure_eeprom, "config");
  take(j, "housekeeping_period_cycles", c.housekeeping_period_cycles, "config");
  take(j, "reset_timeout_s", c.reset_timeout_s, "config");
  if (j.contains("motors")) {
    const json& ms = j.at("motors");
    if (!ms.is_array() || ms.size() != kNumMotors) throw HwConfigError("config.motors: expected an array of 4 motors");
    for (std::size_t i = 0; i < kNumMotors; ++i) {
      c.motors[i] = motor_from_json(ms[i], c.motors[i], "config.motors[" + std::to_string(i) + "]");
    }
  }
  validate(c);
  return c;
}

HwDriverConfig load_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw HwConfigError("config file " + path + ": cannot open");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw HwConfigError("config file " + path + ": bad JSON (" + e.what() + ")");
  }
  try {
    return config_from_json(j);
  } catch (const HwConfigError& e) {
    throw HwConfigError("config file " + path + ": " + e.what());
  }
}

nlohmann::json config_to_json(const HwDriverConfig& c) {
  json j;
  j["port"] = c.port;
  j["baud"] = c.baud;
  j["rate_hz"] = c.rate_hz;
  j["command_timeout_s"] = c.command_timeout_s;
  j["stale_policy"] = c.stale_policy == StalePolicy::kHold ? "hold" : "torque_off";
  j["bus_watchdog_s"] = c.bus_watchdog_s;
  j["reply_timeout_margin_s"] = c.reply_timeout_margin_s;
  j["max_consecutive_errors"] = c.max_consecutive_errors;
  j["return_delay_us"] = c.return_delay_us;
  j["configure_eeprom"] = c.configure_eeprom;
  j["housekeeping_period_cycles"] = c.housekeeping_period_cycles;
  j["reset_timeout_s"] = c.reset_timeout_s;
  j["motors"] = json::array();
  for (const auto& m : c.motors) {
    j["motors"].push_back({{"name", m.name},
                           {"id", m.id},
                           {"min_rad", m.min_rad},
                           {"max_rad", m.max_rad},
                           {"slack_offset_ticks", m.slack_offset_ticks},
                           {"direction", m.direction},
                           {"current_limit_a", m.current_limit_a},
                           {"default_current_a", m.default_current_a},
                           {"default_profile_velocity_rad_s", m.default_profile_velocity_rad_s},
                           {"max_profile_velocity_rad_s", m.max_profile_velocity_rad_s}});
  }
  return j;
}

}  // namespace fg::hw_driver
