// sim_driver: the simulated Model Q hand on the LCM bus, in place of the real hand and its Dynamixel bus.
// Subscribes HAND_COMMAND and PERTURBATION; publishes HAND_STATUS and SIM_TRUTH at 200 Hz and HEALTH.
// --clock real: physics follows wall time and the real-time factor is reported; --clock sim: lockstep
// clock master (SIM_CLOCK / SIM_ACK with the configured participants), as fast as they allow.
// --servo-bus pty (real clock only): the four motors are Dynamixel XM430s on a pseudo-terminal instead
// (fg/sim/servo_link.hpp); hw_driver opens it (--servo-link makes a symlink to it) and does HAND_COMMAND
// and HAND_STATUS, through the real protocol; --servo-config is that hw_driver's configuration file, so
// the servos' IDs, zero offsets and directions agree. SIM_TRUTH, HEALTH and PERTURBATION stay here.
// Exit codes: 0 done or stopped by a signal, 1 the simulation diverged, 2 bad flags or config,
// 3 the model or the bus could not be opened.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <random>

#include "fg/common/main_guard.hpp"
#include "fg/common/bus.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/config.hpp"
#include "fg/common/cube_faces.hpp"
#include "fg/common/validate.hpp"
#include "fg/common/lockstep.hpp"
#include "fg/common/realtime.hpp"
#include "fg/common/log.hpp"
#include "fg/common/shutdown.hpp"
#include "fg/sim/driver_loops.hpp"
#include "fg/sim/driver_node.hpp"
#include "fg/sim/hand_sim.hpp"
#include "fg/sim/mujoco_handlers.hpp"
#ifdef FG_SIM_SERVO_BUS
#include "fg/hw_driver/config.hpp"
#include "fg/sim/servo_link.hpp"
#endif

namespace {

struct Config {
  std::string object = "cube";
  std::string models_dir;
  std::string clock = "real";
  std::string participants = "controller,tracker_sim";
  double duration = 0.0;            // s of simulated time, 0 = until stopped
  double status_rate = 200.0;       // Hz
  double watchdog = 0.25;           // s without a command before holding
  double watchdog_torque_off = 0.0; // s without a command before torque off, 0 = never
  double pedestal_delay = 1.5;      // s after the first command before the stand is lowered, < 0 never
  double startup_timeout = 60.0;    // s (wall) to wait for lockstep participants' first ack
  double ack_timeout = 5.0;         // s (wall) to wait for an ack later
  std::string start;                // initial orientation: cube face A-F or w,x,y,z ("" = the scene's)
  int64_t seed = 0;                 // 0: exact placement; else a seeded offset of it (see below)
  double seed_deg = 2.0;            // largest seeded orientation offset, deg
  double seed_mm = 1.0;             // largest seeded position offset (x, y), mm
};

// The initial orientation named by --start: a cube face (fg/common/cube_faces.hpp) or a unit quaternion.
fg::sim::Quat parse_start(const std::string& text) {
  Eigen::Quaterniond q;
  if (text.size() == 1) {
    const auto face = fg::cube_face_index(text[0]);
    if (!face) throw std::invalid_argument("--start '" + text + "': a face must be one of A-F");
    q = fg::cube_face_orientation(*face);
  } else {
    double v[4];
    if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3]) != 4 || !fg::all_finite(v, 4) ||
        !fg::is_unit_quaternion(v))
      throw std::invalid_argument("--start '" + text + "': expected a face A-F or a unit quaternion w,x,y,z");
    q = Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized();
  }
  return {q.w(), q.x(), q.y(), q.z()};
}

int do_main(int argc, char** argv) {
  fg::log::set_process_name("sim_driver");
  CLI::App app{"Simulated Model Q hand (MuJoCo) behind a Dynamixel-like servo bus"};
  Config cfg;
  std::string lcm_url;
  fg::ConfigBinder bind;
  bind.add("object", &cfg.object, "object: cube, sphere, truck, duck, bunny");
  bind.add("models_dir", &cfg.models_dir, "directory with scene_<object>.xml and assets/ (default: build tree)");
  bind.add("clock", &cfg.clock, "real (follow wall time) or sim (lockstep clock master)");
  bind.add("participants", &cfg.participants, "lockstep participants that must acknowledge, comma-separated, or none");
  bind.add("duration", &cfg.duration, "simulated time to run, s (0 = until stopped)");
  bind.add("status_rate", &cfg.status_rate, "HAND_STATUS / SIM_TRUTH rate, Hz");
  bind.add("watchdog", &cfg.watchdog, "time without a command before holding the last goals, s");
  bind.add("watchdog_torque_off", &cfg.watchdog_torque_off, "time without a command before torque off, s (0 = never)");
  bind.add("pedestal_delay", &cfg.pedestal_delay, "time after the first command before the stand is lowered, s (<0 never)");
  bind.add("startup_timeout", &cfg.startup_timeout, "lockstep: wall time to wait for the participants' first ack, s");
  bind.add("ack_timeout", &cfg.ack_timeout, "lockstep: wall time to wait for an ack, s");
  bind.add("start", &cfg.start, "initial orientation: cube face A-F or w,x,y,z (default: the scene's)");
  bind.add("seed", &cfg.seed, "0: exact initial placement; else offsets it by a seeded random rotation and shift");
  bind.add("seed_deg", &cfg.seed_deg, "largest seeded orientation offset, deg");
  bind.add("seed_mm", &cfg.seed_mm, "largest seeded x/y position offset, mm");
  bind.add_to_cli(app);
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or udpm ttl=0)");
  int rt_priority = 0;  // SCHED_FIFO priority of the physics loop with --clock real (0: normal scheduling)
  app.add_option("--rt_priority", rt_priority, "SCHED_FIFO priority with --clock real (needs root; 0 = normal)")
      ->check(CLI::Range(0, 99));
  std::string servo_bus = "lcm";
  std::string servo_link;
  std::string servo_config;
  app.add_option("--servo-bus", servo_bus,
                 "lcm: HAND_COMMAND / HAND_STATUS here; pty: the motors are XM430 servos on a pseudo-terminal "
                 "for hw_driver (real clock only)")
      ->check(CLI::IsMember({"lcm", "pty"}))
      ->capture_default_str();
  app.add_option("--servo-link", servo_link, "pty: also make a symlink with this path to the pseudo-terminal");
  app.add_option("--servo-config", servo_config,
                 "pty: hw_driver's JSON configuration (servo IDs, slack offsets in ticks, directions, baud in bit/s; "
                 "default: hw_driver's defaults)");
  try {
    app.parse(argc, argv);
    bind.apply_file();
    if (servo_bus == "pty") {
#ifndef FG_SIM_SERVO_BUS
      throw std::invalid_argument("--servo-bus pty: this build has no hw_driver area (virtual servo bus)");
#endif
      if (fg::parse_clock_mode(cfg.clock) != fg::ClockMode::kReal) {
        throw std::invalid_argument("--servo-bus pty runs in real time only (--clock real): hw_driver keeps wall time");
      }
    } else if (!servo_link.empty() || !servo_config.empty()) {
      throw std::invalid_argument("--servo-link / --servo-config need --servo-bus pty");
    }
    fg::parse_clock_mode(cfg.clock);
    fg::sim::parse_participants(cfg.participants);
    if (cfg.status_rate < 10.0 || cfg.status_rate > 1000.0) throw std::invalid_argument("status_rate not in [10, 1000] Hz");
    if (cfg.watchdog <= 0.0) throw std::invalid_argument("watchdog must be > 0 s");
    if (!fg::sim::is_object_name(cfg.object)) {
      throw std::invalid_argument("unknown object '" + cfg.object + "' (cube, sphere, truck, duck, bunny)");
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_driver: %s\n", e.what());
    return 2;
  }
  fg::install_shutdown_handlers();
  fg::sim::install_headless_mujoco_handlers();
  if (!fg::sim::check_mujoco_version()) return 3;

  std::unique_ptr<fg::sim::HandSim> sim;
  try {
    fg::sim::SimConfig sc;
    sc.object = cfg.object;
    sc.models_dir = cfg.models_dir;
    sim = std::make_unique<fg::sim::HandSim>(sc);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_driver: %s\n", e.what());
    return 3;
  }
  if (!sim->load_warning().empty()) FG_LOG_WARN("model warning: %s", sim->load_warning().c_str());
  // Initial placement (the only pose write besides a reset): --start, offset by --seed.
  try {
    if (!cfg.start.empty() || cfg.seed != 0) {
      fg::sim::Pose pose;
      const auto st = sim->object_state();
      pose.position = st.pose.position;
      pose.orientation = cfg.start.empty() ? st.pose.orientation : parse_start(cfg.start);
      if (!cfg.start.empty()) {
        const std::string why = fg::start_tilt_problem(
            Eigen::Quaterniond(pose.orientation[0], pose.orientation[1], pose.orientation[2], pose.orientation[3]),
            cfg.object);
        if (!why.empty()) throw std::invalid_argument("--start '" + cfg.start + "': " + why);
      }
      if (cfg.seed != 0) {
        std::mt19937_64 rng(static_cast<uint64_t>(cfg.seed));
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
        const double angle = u(rng) * cfg.seed_deg * M_PI / 180.0;
        const Eigen::Quaterniond q0(pose.orientation[0], pose.orientation[1], pose.orientation[2], pose.orientation[3]);
        const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)) * q0;
        pose.orientation = {q.w(), q.x(), q.y(), q.z()};
        pose.position[0] += u(rng) * cfg.seed_mm * 1e-3;
        pose.position[1] += u(rng) * cfg.seed_mm * 1e-3;
        FG_LOG_INFO("seed %lld: placement offset %.2f deg, (%.2f, %.2f) mm", static_cast<long long>(cfg.seed),
                    angle * 180.0 / M_PI, (pose.position[0] - st.pose.position[0]) * 1e3,
                    (pose.position[1] - st.pose.position[1]) * 1e3);
      }
      sim->place_object(pose);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_driver: %s\n", e.what());
    return 2;
  }
  if (fg::parse_clock_mode(cfg.clock) == fg::ClockMode::kReal && !fg::apply_rt_priority_flag(rt_priority)) return 2;
  std::unique_ptr<fg::Bus> bus;
  try {
    bus = std::make_unique<fg::Bus>(lcm_url);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_driver: cannot open the bus: %s\n", e.what());
    return 3;
  }
  fg::sim::DriverOptions opt;
  opt.status_rate_hz = cfg.status_rate;
  opt.watchdog.hold_after_s = cfg.watchdog;
  opt.watchdog.torque_off_after_s = cfg.watchdog_torque_off;
  opt.pedestal_retract_delay_s = cfg.pedestal_delay;
  fg::sim::MotorLink* link = nullptr;
#ifdef FG_SIM_SERVO_BUS
  std::unique_ptr<fg::sim::PtyServoLink> pty;
  if (servo_bus == "pty") {
    fg::hw_driver::HwDriverConfig hw;
    try {
      if (!servo_config.empty()) hw = fg::hw_driver::load_config(servo_config);
      fg::hw_driver::validate(hw);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sim_driver: --servo-config: %s\n", e.what());
      return 2;
    }
    for (const auto& d : fg::sim::config_disagreements(hw, opt.limits)) {
      FG_LOG_WARN("servo bus: %s (commands will not mean the same as on --servo-bus lcm)", d.c_str());
    }
    fg::sim::PtyServoLinkOptions po;
    po.mounts = fg::sim::mounts_from_config(hw);
    po.baud = hw.baud;
    po.link_path = servo_link;
    po.limits = opt.limits;
    try {
      pty = std::make_unique<fg::sim::PtyServoLink>(po, *sim);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sim_driver: servo bus: %s\n", e.what());
      return 3;
    }
    link = pty.get();
    FG_LOG_INFO("servo bus: XM430 IDs %d,%d,%d,%d at %d bit/s on %s%s%s (HAND_COMMAND / HAND_STATUS are hw_driver's)",
                po.mounts[0].id, po.mounts[1].id, po.mounts[2].id, po.mounts[3].id, po.baud,
                pty->device_path().c_str(), servo_link.empty() ? "" : " -> ", servo_link.c_str());
  }
#endif
  fg::sim::DriverNode node(*bus, *sim, opt, link);
  FG_LOG_INFO("object %s, scene %s, clock %s, bus %s", cfg.object.c_str(), sim->scene_path().c_str(),
              cfg.clock.c_str(), bus->url().c_str());

  fg::sim::LoopOptions lo;
  lo.duration_s = cfg.duration;
  lo.participants = fg::sim::parse_participants(cfg.participants);
  lo.startup_timeout_s = cfg.startup_timeout;
  lo.ack_timeout_s = cfg.ack_timeout;
  const auto rep = fg::parse_clock_mode(cfg.clock) == fg::ClockMode::kReal
                       ? fg::sim::run_realtime(*bus, node, cfg.status_rate, lo)
                       : fg::sim::run_lockstep(*bus, node, lo);
  const double wall = rep.wall_s;
  node.health().publish_now(node.sim_utime());
  std::printf("sim_driver: object=%s sim_s=%.3f wall_s=%.3f rtf=%.2f commands=%lld rejected=%lld clamped=%lld "
              "perturbations=%lld dropped=%d diverged=%d\n",
              cfg.object.c_str(), node.sim_utime() * 1e-6, wall, wall > 0 ? node.sim_utime() * 1e-6 / wall : 0.0,
              static_cast<long long>(node.commands_accepted()), static_cast<long long>(node.commands_rejected()),
              static_cast<long long>(node.commands_clamped()), static_cast<long long>(node.perturbations_applied()),
              sim->dropped() ? 1 : 0, sim->diverged() ? 1 : 0);
  if (fg::parse_clock_mode(cfg.clock) != fg::ClockMode::kReal) {
    std::printf("sim_driver: lockstep ticks=%lld physics_s=%.3f publish_s=%.3f wait_s=%.3f waits(n/mean_ms/max_ms) %s\n",
                static_cast<long long>(rep.ticks), rep.physics_s, rep.publish_s, rep.wait_s, rep.waits.c_str());
  }
#ifdef FG_SIM_SERVO_BUS
  if (pty) {
    const auto st = pty->stats();
    std::printf("sim_driver: servo bus instructions=%llu replies=%llu bytes_in=%llu bytes_out=%llu crc_errors=%llu\n",
                static_cast<unsigned long long>(st.instructions), static_cast<unsigned long long>(st.replies),
                static_cast<unsigned long long>(st.bytes_in), static_cast<unsigned long long>(st.bytes_out),
                static_cast<unsigned long long>(st.parser.crc_errors));
  }
#endif
  std::fflush(stdout);
  return sim->diverged() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("sim_driver", do_main, argc, argv, 3); }
