// hw_driver: the Model Q's hardware driver. Talks Dynamixel Protocol 2.0 to four XM430 servos on a serial
// port (a U2D2 on /dev/ttyUSB0), subscribes HAND_COMMAND and publishes HAND_STATUS at the servo-bus rate
// (200 Hz) and HEALTH, exactly as sim_driver does, so the controller cannot tell the two apart.
// Real time only. Safety behaviour (bus watchdog, stale commands, clamps, fault latch and the torque-edge
// reset) is documented in docs/hw_driver.md.
//
// Exit codes (docs/ARCHITECTURE.md): 0 clean shutdown (SIGINT/SIGTERM), 1 unexpected error, 2 bad flags
// or configuration (including --clock sim: hardware runs in real time only), 3 the LCM bus, the serial
// port or the servos could not be opened or started.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "fg/common/main_guard.hpp"
#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/health.hpp"
#include "fg/common/log.hpp"
#include "fg/common/rate_loop.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/common/shutdown.hpp"
#include "fg/hw_driver/config.hpp"
#include "fg/hw_driver/driver_core.hpp"
#include "fg/hw_driver/hand_bus.hpp"
#include "fg/common/realtime.hpp"
#include "fg/hw_driver/serial_port.hpp"
#include "fglcm/hand_command_t.hpp"
#include "fglcm/hand_status_t.hpp"
#include "fglcm/health_t.hpp"

namespace {

using fg::hw_driver::Clock;

struct Flags {
  std::string config_file;
  std::string port;
  int baud = 0;
  std::string ids;
  double rate_hz = 0.0;
  double command_timeout_s = 0.0;
  std::string stale_policy;
  std::string lcm_url;
  double stats_period_s = 10.0;
  int rt_priority = 0;
  std::string clock = "real";
};

std::vector<int> parse_ids(const std::string& text) {
  std::vector<int> ids;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    const int id = std::stoi(item, &used);
    if (used != item.size()) throw std::invalid_argument("bad servo ID '" + item + "'");
    ids.push_back(id);
  }
  return ids;
}

fg::hw_driver::CommandIn to_command(const fglcm::hand_command_t& m) {
  fg::hw_driver::CommandIn c;
  c.seq = m.seq;
  for (std::size_t i = 0; i < fg::hw_driver::kNumMotors; ++i) {
    c.goal_position[i] = m.goal_position[i];
    c.torque_enable[i] = m.torque_enable[i];
    c.current_limit[i] = m.current_limit[i];
    c.profile_velocity[i] = m.profile_velocity[i];
  }
  return c;
}

fglcm::hand_status_t to_message(const fg::hw_driver::StatusOut& s, int64_t utime) {
  fglcm::hand_status_t m{};
  m.utime = utime;
  m.seq = s.seq;
  m.last_command_seq = s.last_command_seq;
  for (std::size_t i = 0; i < fg::hw_driver::kNumMotors; ++i) {
    m.present_position[i] = s.present_position[i];
    m.present_velocity[i] = s.present_velocity[i];
    m.present_current[i] = s.present_current[i];
    m.hardware_error[i] = static_cast<int8_t>(s.hardware_error[i]);
    m.torque_enabled[i] = s.torque_enabled[i];
  }
  m.driver_state = static_cast<int8_t>(s.state);
  m.commands_rejected = s.commands_rejected;
  m.commands_clamped = s.commands_clamped;
  m.bus_errors = s.bus_errors;
  m.bus_rate_hz = s.bus_rate_hz;
  return m;
}

int do_main(int argc, char** argv) {
  fg::log::set_process_name("hw_driver");
  Flags f;
  CLI::App app{"Dynamixel Protocol 2.0 driver of the Model Q's four XM430 servos: HAND_COMMAND in, "
               "HAND_STATUS (200 Hz) and HEALTH out. Drop-in replacement for sim_driver."};
  app.add_option("--config", f.config_file, "JSON configuration (hw_driver/config/model_q.json is the reference)");
  app.add_option("--port", f.port, "serial device of the servo bus, e.g. /dev/ttyUSB0 (overrides the config)");
  app.add_option("--baud", f.baud, "bus rate, bit/s; the servos must use the same (overrides the config)");
  app.add_option("--ids", f.ids, "servo IDs in hand_command_t motor order: rotary pair, finger 3, finger 4, palm, e.g. 1,2,3,4");
  app.add_option("--rate", f.rate_hz, "bus cycle and HAND_STATUS rate, Hz (overrides the config)");
  app.add_option("--command-timeout", f.command_timeout_s, "no HAND_COMMAND for this long -> stale policy, s");
  app.add_option("--stale-policy", f.stale_policy, "on stale commands: hold (keep last goals, torque on) or torque_off")
      ->check(CLI::IsMember({"hold", "torque_off"}));
  app.add_option("--lcm-url", f.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL, else udpm ttl=0)");
  app.add_option("--stats-period", f.stats_period_s, "period of the statistics log line, s (0 = never)");
  app.add_option("--clock", f.clock, "clock mode; hardware runs in real time only")->check(CLI::IsMember({"real", "sim"}));
  app.add_option("--rt-priority", f.rt_priority, "SCHED_FIFO priority of the bus loop, 1..99 (0 = normal scheduling)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (f.clock != "real") {
    FG_LOG_ERROR("--clock %s: the hardware driver runs in real time only (use --clock real)", f.clock.c_str());
    return 2;
  }
  fg::hw_driver::HwDriverConfig cfg;
  try {
    if (!f.config_file.empty()) cfg = fg::hw_driver::load_config(f.config_file);
    if (!f.port.empty()) cfg.port = f.port;
    if (f.baud != 0) cfg.baud = f.baud;
    if (f.rate_hz != 0.0) cfg.rate_hz = f.rate_hz;
    if (f.command_timeout_s != 0.0) cfg.command_timeout_s = f.command_timeout_s;
    if (!f.stale_policy.empty()) {
      cfg.stale_policy = f.stale_policy == "hold" ? fg::hw_driver::StalePolicy::kHold : fg::hw_driver::StalePolicy::kTorqueOff;
    }
    if (!f.ids.empty()) {
      const std::vector<int> ids = parse_ids(f.ids);
      if (ids.size() != fg::hw_driver::kNumMotors) throw fg::hw_driver::HwConfigError("--ids needs 4 IDs");
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] < 0 || ids[i] > 252) throw fg::hw_driver::HwConfigError("--ids: " + std::to_string(ids[i]) + " not in 0..252");
        cfg.motors[i].id = static_cast<std::uint8_t>(ids[i]);
      }
    }
    fg::hw_driver::validate(cfg);
  } catch (const std::exception& e) {
    FG_LOG_ERROR("configuration: %s", e.what());
    return 2;
  }

  fg::install_shutdown_handlers();
  if (f.rt_priority > 0) {
    std::string why;
    if (fg::set_thread_realtime_priority(f.rt_priority, &why)) {
      FG_LOG_INFO("bus loop runs at SCHED_FIFO priority %d", f.rt_priority);
    } else {
      FG_LOG_WARN("%s; running with normal scheduling", why.c_str());
    }
  }
  std::unique_ptr<fg::Bus> bus;
  try {
    bus = std::make_unique<fg::Bus>(f.lcm_url);
  } catch (const std::exception& e) {
    FG_LOG_ERROR("LCM: %s", e.what());
    return 3;
  }
  fg::HealthReporter health(*bus, fglcm::health_t::PROC_HW_DRIVER);

  std::unique_ptr<fg::hw_driver::SerialPort> port;
  std::unique_ptr<fg::hw_driver::HandBus> hand_bus;
  std::unique_ptr<fg::hw_driver::HandDriver> driver;
  try {
    std::string warning;
    port = std::make_unique<fg::hw_driver::SerialPort>(cfg.port, cfg.baud, &warning);
    if (!warning.empty()) FG_LOG_WARN("%s", warning.c_str());
    hand_bus = std::make_unique<fg::hw_driver::HandBus>(*port, cfg.return_delay_us * 1e-6, cfg.reply_timeout_margin_s);
    driver = std::make_unique<fg::hw_driver::HandDriver>(*hand_bus, cfg);
    driver->start(Clock::now());
    for (const auto& r : driver->take_reports()) FG_LOG_INFO("%s", r.c_str());
  } catch (const std::exception& e) {
    if (driver) {
      for (const auto& r : driver->take_reports()) FG_LOG_WARN("%s", r.c_str());
    }
    FG_LOG_ERROR("start-up failed: %s", e.what());
    health.set(fglcm::health_t::SEV_FATAL, fg::hw_driver::health_code::kStartFailed, std::string("start-up: ") + e.what());
    health.publish_now(fg::wall_utime());
    return 3;
  }
  FG_LOG_INFO("on %s at %d bit/s, %.0f Hz; servo IDs %d,%d,%d,%d; stale policy %s after %.0f ms", cfg.port.c_str(),
              cfg.baud, cfg.rate_hz, cfg.motors[0].id, cfg.motors[1].id, cfg.motors[2].id, cfg.motors[3].id,
              cfg.stale_policy == fg::hw_driver::StalePolicy::kHold ? "hold" : "torque_off", cfg.command_timeout_s * 1e3);

  fg::SafeSubscriber<fglcm::hand_command_t> commands(*bus, fg::channels::kHandCommand);
  commands.set_callback([&](const fglcm::hand_command_t& m) { driver->on_command(to_command(m), Clock::now()); });

  fg::FixedRateLoop loop = fg::FixedRateLoop::from_rate(cfg.rate_hz, [&](Clock::time_point deadline) {
    bus->wait_until(deadline);
  });
  int64_t upstream_rejects = 0;
  double max_cycle_us = 0.0, max_bus_us = 0.0;
  auto last_stats = Clock::now();
  while (!fg::shutdown_requested()) {
    loop.wait_next();
    const auto now = Clock::now();
    if (commands.rejected() > upstream_rejects) {
      driver->count_rejected(commands.rejected() - upstream_rejects);
      upstream_rejects = commands.rejected();
    }
    const fg::hw_driver::StatusOut& s = driver->cycle(now);
    const int64_t utime = fg::wall_utime();
    bus->publish(fg::channels::kHandStatus, to_message(s, utime));
    for (const auto& r : driver->take_reports()) FG_LOG_WARN("%s", r.c_str());
    const fg::hw_driver::HealthOut h = driver->health(now);
    health.set(static_cast<int8_t>(h.severity), h.code, h.text);
    health.set_counts(commands.accepted(), s.commands_rejected, loop.overruns());
    health.tick(utime);
    max_cycle_us = std::max(max_cycle_us, driver->last_cycle().duration_us);
    max_bus_us = std::max(max_bus_us, driver->last_cycle().bus_time_us);
    if (f.stats_period_s > 0.0 && now - last_stats > std::chrono::duration<double>(f.stats_period_s)) {
      last_stats = now;
      const auto& c = driver->counters();
      FG_LOG_INFO("state %s, %.1f Hz, cycle max %.0f us (bus %.0f us on the wire), overruns %lld, bus errors %lld "
                  "(crc %llu, timeout %llu, wrong id %llu, status %llu, noise %llu), alerts %llu, rejected %lld, clamped %lld",
                  fg::hw_driver::driver_state_name(s.state), s.bus_rate_hz, max_cycle_us, max_bus_us,
                  static_cast<long long>(loop.overruns()), static_cast<long long>(s.bus_errors),
                  static_cast<unsigned long long>(c.crc_errors), static_cast<unsigned long long>(c.timeouts),
                  static_cast<unsigned long long>(c.wrong_ids), static_cast<unsigned long long>(c.status_errors),
                  static_cast<unsigned long long>(c.noise), static_cast<unsigned long long>(c.alerts),
                  static_cast<long long>(s.commands_rejected), static_cast<long long>(s.commands_clamped));
      max_cycle_us = max_bus_us = 0.0;
    }
  }
  driver->stop();
  for (const auto& r : driver->take_reports()) FG_LOG_INFO("%s", r.c_str());
  health.set(fglcm::health_t::SEV_OK, 0, "exiting: torque off");
  health.publish_now(fg::wall_utime());
  FG_LOG_INFO("shutdown (signal %d)", fg::shutdown_signal());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("hw_driver", do_main, argc, argv, 1); }
