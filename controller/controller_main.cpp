// The controller process: Alg. 3 ObjectControl at a fixed 60 Hz, aligned with tracker frames.
//
// Subscribes OBJECT_POSE (tracker), HAND_STATUS (driver) and PLAN (planner); publishes HAND_COMMAND,
// PLAN_REQUEST, CONTROLLER_STATUS and HEALTH. It never subscribes to SIM_TRUTH. Runs in real time or as
// a lockstep participant (--clock sim). Writes <out>/controller_result.json when it finishes, stops, or
// is interrupted.
//
// Exit codes: 0 task done (or interrupted by a signal), 1 the task stopped before its goal,
// 2 bad flags or configuration, 3 the bus could not be opened.
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/config.hpp"
#include "fg/common/cube_faces.hpp"
#include "fg/modes/gait_config_io.hpp"
#include "fg/common/health.hpp"
#include "fg/common/log.hpp"
#include "fg/common/realtime.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/common/shutdown.hpp"
#include "fg/controller/goal.hpp"
#include "fg/controller/object_control.hpp"
#include "fg/modes/model_q_modes.hpp"
#include "fglcm/hand_command_t.hpp"

namespace {
using namespace fg;
using CS = fglcm::controller_status_t;

struct Options {
  std::string lcm_url;
  std::string clock = "real";
  std::string object = "cube";
  std::string start = "A";
  std::string goal = "B";
  std::string sequence;
  std::string position;
  std::string translate;
  std::string out;
  int64_t seed = 1;
  double rate_hz = channels::kControlRateHz;
  int rt_priority = 0;  // SCHED_FIFO priority of the control loop with --clock real (0: normal scheduling)
  std::string gait;     // JSON file of gait-parameter overrides (empty: the object's defaults)
  bool check_task = false;  // validate the task (goals, gait, configuration) and exit, touching no bus
  bool trace_modes = false;  // log the mode library's decisions (debugging: a log write in the ticks that make them)
};

void bind_config(ConfigBinder& b, controller::ControlConfig& c) {
  b.add("rho", &c.rho, "modal transition threshold, rad");
  b.add("planner_step_deg", &c.planner_step_deg, "planner enumeration step, deg");
  b.add("variant", &c.variant, "planner variant: 1 fast, 0 paper");
  b.add("sigma_rz_deg", &c.sigma_rz_deg, "initial yaw action size, deg");
  b.add("sigma_rx_deg", &c.sigma_rx_deg, "initial roll action size, deg");
  b.add("sigma_min_deg", &c.sigma_min_deg, "smallest adaptive sigma_R, deg");
  b.add("sigma_max_deg", &c.sigma_max_deg, "largest adaptive sigma_R, deg");
  b.add("lambda", &c.lambda, "sigma_R update interpolant, 0..1");
  b.add("min_action_deg", &c.min_action_deg, "plan rotations below this are skipped, deg");
  b.add("degenerate_theta_deg", &c.degenerate_theta_deg, "merge the yaws of a plan this near theta 0 or pi, deg");
  b.add("reorder_tol_deg", &c.reorder_tol_deg, "roll first when skipping the plan's first yaw moves its end by at most this, deg");
  b.add("tau_r_deg", &c.tau_r_deg, "goal orientation threshold, deg");
  b.add("roll_after_translation", &c.roll_after_translation, "one roll in place when a translation left the orientation off");
  b.add("tau_t_before_roll_mm", &c.tau_t_before_roll_mm, "translation threshold before that roll, mm");
  b.add("reach_tau_r_deg", &c.reach_tau_r_deg, "goal threshold where the rest is out of the gait's reach, deg");
  b.add("paper_distance", &c.paper_distance, "use the paper's dist_R for the goal test (default geodesic)");
  b.add("tau_t_mm", &c.tau_t_mm, "goal position threshold, mm");
  b.add("recovery_tau_mm", &c.recovery_tau_mm, "recovery threshold tau_T from T_center, mm");
  b.add("sigma_t_mm", &c.sigma_t_mm, "translation step, mm");
  b.add("center_from_grasp", &c.center_from_grasp, "T_center = position after the grasp");
  b.add("center_x", &c.center_x, "T_center x if not from the grasp, m");
  b.add("center_y", &c.center_y, "T_center y, m");
  b.add("center_z", &c.center_z, "T_center z, m");
  b.add("pose_stale_ms", &c.pose_stale_ms, "hold the grasp when the newest pose is older, ms");
  b.add("status_stale_ms", &c.status_stale_ms, "hold the grasp when the motor status is older, ms");
  b.add("stale_hold_ms", &c.stale_hold_ms, "stop when inputs stay stale this long, ms (0 = stop at once)");
  b.add("plan_timeout_ms", &c.plan_timeout_ms, "stop when no plan reply within, ms");
  b.add("settle_ms", &c.settle_ms, "wait after an action before measuring it, ms");
  b.add("drop_distance_mm", &c.drop_distance_mm, "estimate this far from T_center = dropped, mm");
  b.add("task_timeout_s", &c.task_timeout_s, "task time limit, s (stack time)");
  b.add("startup_timeout_s", &c.startup_timeout_s, "time to get a first pose and status, s");
  b.add("max_actions", &c.max_actions, "action limit");
  b.add("no_progress_actions", &c.no_progress_actions, "stop after this many rotations without progress (0 = never)");
  b.add("progress_deg", &c.progress_deg, "what counts as progress toward the goal, deg");
  b.add("progress_mm", &c.progress_mm, "what counts as progress of a translation toward its target, mm");
  b.add("refuse_unholdable_goals", &c.refuse_unholdable_goals,
        "refuse a goal no orientation the modes hold the object in comes within tau_r_deg of");
}

// HEALTH code while holding the grasp on stale inputs (warn); a stop reports its STOP_* value (fault).
constexpr int32_t kHealthHolding = 20;

// Poses are usable once their publish time has passed in stack time (the tracker's latency).
class PoseQueue {
 public:
  void push(const fglcm::object_pose_t& p) {
    newest_capture_ = std::max(newest_capture_, p.capture_utime);
    q_.push_back(p);
    if (q_.size() > 64) q_.pop_front();
  }
  std::optional<fglcm::object_pose_t> newest_usable(int64_t now) {
    while (!q_.empty() && q_.front().utime <= now) {
      newest_ = q_.front();
      q_.pop_front();
    }
    return newest_;
  }
  // Capture time of the newest pose received, usable or not (0: none yet).
  int64_t newest_capture_utime() const { return newest_capture_; }

 private:
  std::deque<fglcm::object_pose_t> q_;
  std::optional<fglcm::object_pose_t> newest_;
  int64_t newest_capture_ = 0;
};

void write_result(const std::string& out_dir, const Options& o, const controller::ObjectControl& ctl,
                  const nlohmann::json& config, double elapsed_s, int64_t overruns, int64_t rejected) {
  if (out_dir.empty()) return;
  const auto& s = ctl.last_status();
  nlohmann::json j;
  j["object"] = o.object;
  j["start"] = o.start;
  j["goal"] = o.sequence.empty() ? o.goal : o.sequence;
  // The task as given, so that score_run can rescore the run from its folder alone.
  j["task"] = {{"goal", o.goal}, {"sequence", o.sequence}, {"position", o.position}, {"translate", o.translate}};
  j["phase"] = controller::phase_name(ctl.phase());
  j["success"] = ctl.succeeded();
  j["reason"] = ctl.succeeded() ? "goal reached" : std::string(controller::stop_reason_name(ctl.stop_reason())) +
                                                       (ctl.stop_text().empty() ? "" : ": " + ctl.stop_text());
  j["goals_reached"] = ctl.goals_reached();
  j["est_err_deg"] = s.err_rot_geodesic * 180.0 / M_PI;
  j["est_pos_err_mm"] = s.err_pos * 1e3;
  j["elapsed_s"] = elapsed_s;
  j["plan_time_s"] = ctl.plan_time_total_s();
  j["plans"] = ctl.plan_replies();
  j["n_actions"] = s.n_actions;
  j["n_regrasps"] = s.n_regrasps;
  j["n_recoveries"] = s.n_recoveries;
  j["overruns"] = overruns;
  j["holds"] = ctl.holds();
  j["hold_time_s"] = ctl.hold_time_s();
  j["longest_hold_ms"] = ctl.longest_hold_ms();
  j["pose_age_p50_ms"] = ctl.pose_age_ms(0.5);
  j["pose_age_p99_ms"] = ctl.pose_age_ms(0.99);
  j["pose_age_max_ms"] = ctl.pose_age_max_ms();
  j["messages_rejected"] = rejected;
  j["seed"] = o.seed;
  j["config"] = config;
  std::filesystem::create_directories(out_dir);
  const std::string path = out_dir + "/controller_result.json";
  std::ofstream f(path + ".tmp");
  f << j.dump(2) << "\n";
  f.close();
  std::filesystem::rename(path + ".tmp", path);
  FG_LOG_INFO("wrote %s", path.c_str());
}

int do_main(int argc, char** argv) {
  log::set_process_name("controller");
  Options o;
  controller::ControlConfig cfg;
  modes::ModelQModesConfig mode_cfg;
  ConfigBinder binder;
  bind_config(binder, cfg);
  CLI::App app{"Alg. 3 ObjectControl at a fixed rate over LCM"};
  app.add_option("--lcm-url", o.lcm_url, "LCM URL (default $LCM_DEFAULT_URL or udpm ttl=0)");
  app.add_option("--clock", o.clock, "real | sim (lockstep participant)")->check(CLI::IsMember({"real", "sim"}));
  app.add_option("--object", o.object, "object: its gait and the orientations it can be held in (recorded in the result file)")
      ->check(CLI::IsMember({"cube", "sphere", "truck", "duck", "bunny"}));
  app.add_option("--start", o.start, "start face or w,x,y,z (for the result file; sim_driver places it)");
  app.add_option("--goal", o.goal, "goal: face A-F or w,x,y,z");
  app.add_option("--sequence", o.sequence, "sequence of faces, e.g. F,A,B,C,D,E,F (overrides --goal)");
  app.add_option("--position", o.position, "goal position x,y,z in m (translated last)");
  app.add_option("--translate", o.translate,
                 "0,dy,dz in m: translate by this from the workspace centre once the last orientation is reached");
  app.add_option("--out", o.out, "folder for controller_result.json");
  app.add_option("--seed", o.seed, "seed (recorded only; the controller is deterministic)");
  app.add_option("--rate", o.rate_hz, "control rate, Hz")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--gait", o.gait, "JSON file of gait parameters (keys: GaitConfig field names) over the object's");
  app.add_option("--rt_priority", o.rt_priority, "SCHED_FIFO priority with --clock real (needs root; 0 = normal)")
      ->check(CLI::Range(0, 99));
  app.add_flag("--trace_modes", o.trace_modes,
               "log every decision of the mode library (phases ended, checks, recoveries) to this log (debugging)");
  app.add_flag("--check-task", o.check_task,
               "check the task (goals, gait, configuration) as the controller would, print it and exit: 0 ok, 2 refused");
  binder.add_to_cli(app);
  try {
    app.parse(argc, argv);
    binder.apply_file();
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const ConfigError& e) {
    FG_LOG_ERROR("%s", e.what());
    return 2;
  }

  std::vector<controller::Goal> goals;
  std::unique_ptr<controller::ObjectControl> ctl;
  try {
    goals = o.sequence.empty() ? std::vector<controller::Goal>{controller::parse_orientation_goal(o.goal)}
                               : controller::parse_face_sequence(o.sequence);
    if (!o.position.empty()) goals.back().position = controller::parse_position(o.position);
    if (!o.translate.empty()) {
      if (!o.position.empty()) throw std::invalid_argument("--position and --translate exclude each other");
      goals.back().offset = controller::parse_translation(o.translate);
    }
    // The start is sim_driver's (or the rig's) to place; a start that cannot rest on the stand is
    // refused here too, so launch.sh's task check catches it before anything starts.
    const Eigen::Quaterniond start = controller::parse_orientation_goal(o.start, "start").orientation;
    const std::string why = fg::start_tilt_problem(start, o.object);
    if (!why.empty()) throw std::invalid_argument("start " + o.start + ": " + why);
    mode_cfg = modes::model_q_config_for(o.object);
    if (!o.gait.empty()) mode_cfg.gait = modes::load_gait_overrides(o.gait, mode_cfg.gait);
    auto executor = modes::make_model_q_executor(mode_cfg);
    if (o.trace_modes) executor->set_trace([](const std::string& line) { FG_LOG_INFO("modes: %s", line.c_str()); });
    ctl = std::make_unique<controller::ObjectControl>(cfg, goals, std::move(executor));
    // A goal the object's gait cannot bring it to from this start (a gait without rolls only yaws it)
    // is refused here rather than by the mode library once the run has begun.
    if (cfg.refuse_unholdable_goals) {
      if (const std::string far = ctl->unreachable_goal(start); !far.empty()) throw std::invalid_argument(far);
    }
  } catch (const std::exception& e) {
    FG_LOG_ERROR("bad task: %s", e.what());
    return 2;
  }
  if (o.check_task) {
    std::printf("task ok: object %s, %zu goal(s)\n", o.object.c_str(), goals.size());
    return 0;
  }
  if (o.clock == "real" && !apply_rt_priority_flag(o.rt_priority)) return 2;

  install_shutdown_handlers();
  std::unique_ptr<Bus> bus;
  try {
    bus = std::make_unique<Bus>(o.lcm_url);
  } catch (const BusError& e) {
    FG_LOG_ERROR("%s", e.what());
    return 3;
  }
  SafeSubscriber<fglcm::object_pose_t> pose_sub(*bus, channels::kObjectPose);
  SafeSubscriber<fglcm::hand_status_t> status_sub(*bus, channels::kHandStatus);
  SafeSubscriber<fglcm::plan_t> plan_sub(*bus, channels::kPlan);
  PoseQueue poses;
  pose_sub.set_callback([&](const fglcm::object_pose_t& p) { poses.push(p); });
  std::optional<fglcm::plan_t> reply;
  plan_sub.set_callback([&](const fglcm::plan_t& p) { reply = p; });
  HealthReporter health(*bus, fglcm::health_t::PROC_CONTROLLER);

  TickSourceOptions to;
  to.mode = parse_clock_mode(o.clock);
  to.rate_hz = o.rate_hz;
  to.participant = fglcm::health_t::PROC_CONTROLLER;
  auto ticks = make_tick_source(*bus, to);
  FG_LOG_INFO("running at %.0f Hz, clock %s, %zu goal(s), bus %s", o.rate_hz, o.clock.c_str(), goals.size(),
              bus->url().c_str());

  int64_t seq = 0;
  int64_t first_utime = -1;
  auto last_progress = std::chrono::steady_clock::now() - std::chrono::seconds(2);
  fg::TickSource::Tick tick;
  bool interrupted = false;
  int64_t last_request_id = -1;
  while (true) {
    if (!ticks->next(&tick)) {
      interrupted = shutdown_requested();
      if (!interrupted) {
        FG_LOG_ERROR("stopping: %s", ticks->stop_reason().c_str());
        ctl->request_stop(CS::STOP_DRIVER_FAULT, ticks->stop_reason());
      } else {
        ctl->request_stop(CS::STOP_USER, "interrupted");
      }
      break;
    }
    if (first_utime < 0) first_utime = tick.utime;
    controller::TickInput in;
    in.now_utime = tick.utime;
    in.pose = poses.newest_usable(tick.utime);
    in.newest_capture_utime = poses.newest_capture_utime();
    if (status_sub.has_message()) in.status = status_sub.latest();
    if (reply && reply->request_id == last_request_id) in.plan = reply;
    reply.reset();

    auto out = ctl->tick(in);
    for (const auto& e : out.events) FG_LOG_INFO("%s", e.c_str());
    if (out.send_command) {
      fglcm::hand_command_t cmd{};
      cmd.utime = tick.utime;
      cmd.seq = seq++;
      for (int i = 0; i < modes::kNumMotors; ++i) {
        cmd.goal_position[i] = out.command.goal_position[i];
        cmd.torque_enable[i] = out.command.torque_enable[i];
        cmd.current_limit[i] = out.command.current_limit[i];
        cmd.profile_velocity[i] = out.command.profile_velocity[i];
      }
      bus->publish(channels::kHandCommand, cmd);
    }
    if (out.plan_request) {
      out.plan_request->utime = tick.utime;
      last_request_id = out.plan_request->request_id;
      bus->publish(channels::kPlanRequest, *out.plan_request);
      if (ticks->lockstep()) {
        // Planning takes no simulated time: hold this tick until the reply is in (bounded in wall time).
        const auto deadline = std::chrono::steady_clock::now() +
                              std::chrono::microseconds(static_cast<int64_t>(cfg.plan_timeout_ms * 1e3));
        while (!(reply && reply->request_id == last_request_id) && std::chrono::steady_clock::now() < deadline &&
               !shutdown_requested()) {
          ticks->service(std::chrono::milliseconds(5));
        }
      }
    }
    out.status.overruns = ticks->overruns();
    bus->publish(channels::kControllerStatus, out.status);
    const int64_t rejected = pose_sub.rejected() + status_sub.rejected() + plan_sub.rejected();
    health.set_counts(pose_sub.accepted() + status_sub.accepted() + plan_sub.accepted(), rejected, ticks->overruns());
    if (ctl->phase() == CS::PHASE_STOPPED) {
      health.set(fglcm::health_t::SEV_FAULT, ctl->stop_reason(), ctl->stop_text());
    } else if (ctl->holding()) {
      health.set(fglcm::health_t::SEV_WARN, kHealthHolding, "holding the grasp: " + ctl->hold_text());
    } else {
      health.ok();
    }
    health.tick(tick.utime);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_progress >= std::chrono::seconds(1) || out.finished) {
      last_progress = now;
      std::fprintf(stderr, "progress phase=%s goal=%d/%zu err=%.1fdeg pos_err=%.1fmm actions=%lld t=%.1fs\n",
                   controller::phase_name(out.status.phase), out.status.goal_index + 1, goals.size(),
                   out.status.err_rot_geodesic * 180.0 / M_PI, out.status.err_pos * 1e3,
                   static_cast<long long>(out.status.n_actions), (tick.utime - first_utime) * 1e-6);
      std::fflush(stderr);
    }
    ticks->done();
    if (out.finished) break;
  }
  ticks->leave();
  const double elapsed = first_utime < 0 ? 0.0 : (ticks->now_utime() - first_utime) * 1e-6;
  const int64_t rejected = pose_sub.rejected() + status_sub.rejected() + plan_sub.rejected();
  nlohmann::json config = binder.to_json();
  config["gait"] = modes::gait_to_json(mode_cfg.gait);
  if (!o.gait.empty()) config["gait_file"] = o.gait;
  write_result(o.out, o, *ctl, config, elapsed, ticks->overruns(), rejected);
  if (ctl->pose_age_ms(0.5) >= 0.0) {
    FG_LOG_INFO("pose age at the ticks (now - capture of the newest pose): median %.0f ms, p99 %.0f ms, max %.0f ms "
                "(stale past %.0f ms); holds %lld, longest %.0f ms; overruns %lld",
                ctl->pose_age_ms(0.5), ctl->pose_age_ms(0.99), ctl->pose_age_max_ms(), cfg.pose_stale_ms,
                static_cast<long long>(ctl->holds()), ctl->longest_hold_ms(), static_cast<long long>(ticks->overruns()));
  }
  FG_LOG_INFO("%s: %s", controller::phase_name(ctl->phase()),
              ctl->succeeded() ? "goal reached" : controller::stop_reason_name(ctl->stop_reason()));
  if (ctl->succeeded() || interrupted) return 0;
  return 1;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("controller", do_main, argc, argv, 1); }
