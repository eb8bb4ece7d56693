// planner: the planning process. Serves plan_request_t on PLAN_REQUEST and answers each with a plan_t on
// PLAN (same request_id): Alg. 1 SO3Plan (paper or fast variant, per request) and Alg. 2
// TranslationPlan. A request that fails validation gets a STATUS_BAD_REQUEST reply with its error code;
// a datagram that does not even decode as plan_request_t is counted (it has no request_id to answer).
// Health (counts of requests and rejects) goes out on HEALTH at 1 Hz and on change.
//
// Exit codes: 0 stopped by SIGINT/SIGTERM, 1 cannot open the LCM bus, 2 bad flag or configuration (or
// --rt_priority refused).
#include <chrono>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/config.hpp"
#include "fg/common/health.hpp"
#include "fg/common/log.hpp"
#include "fg/common/shutdown.hpp"
#include "fg/planner/node.hpp"
#include "fg/common/realtime.hpp"
#include "fg/planner/service.hpp"

namespace {

using fg::planner::kDegToRad;

// Health codes of the planner (docs: planner/README.md).
constexpr int32_t kHealthBadRequests = 1;  // bad requests or undecodable datagrams seen in the last period

struct PlannerFlags {
  std::string lcm_url;
  double paper_min_step_deg = 0.5;
  std::string translation_axes = "yz";
  double translation_tolerance_m = 0.002;
  double weight_z = 1.0;
  double weight_x = 1.0;
  double palm_stroke_deg = 110.0;
  double regrasp_cost = 0.0;
  double rot_z_rad_per_s = 0.26;
  double rot_x_rad_per_s = 0.26;
};

bool make_config(const PlannerFlags& f, fg::planner::ServiceConfig* cfg, std::string* why) {
  cfg->paper_min_step_rad = f.paper_min_step_deg * kDegToRad;
  cfg->translation.available = {false, false, false};
  for (char c : f.translation_axes) {
    if (c == 'y') cfg->translation.available[1] = true;
    else if (c == 'z') cfg->translation.available[2] = true;
    else {
      *why = "translation_axes may hold only 'y' and 'z' (plan_t has no x translation mode), got '" +
             f.translation_axes + "'";
      return false;
    }
  }
  cfg->translation.unreachable_tolerance_m = f.translation_tolerance_m;
  cfg->fast.weight_z = f.weight_z;
  cfg->fast.weight_x = f.weight_x;
  cfg->fast.palm_stroke_rad = f.palm_stroke_deg * kDegToRad;
  cfg->fast.regrasp_cost = f.regrasp_cost;
  cfg->timing.rot_z_rad_per_s = f.rot_z_rad_per_s;
  cfg->timing.rot_x_rad_per_s = f.rot_x_rad_per_s;
  return true;
}

int do_main(int argc, char** argv) {
  fg::log::set_process_name("planner");
  CLI::App app{"Serves SO3Plan/TranslationPlan requests (PLAN_REQUEST -> PLAN) over LCM"};
  PlannerFlags f;
  app.add_option("--lcm-url", f.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL, else udpm with ttl=0)");
  int rt_priority = 0;
  app.add_option("--rt_priority", rt_priority,
                 "SCHED_FIFO priority 1..99 for the serving thread (0 = normal time-sharing); needs CAP_SYS_NICE")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  fg::ConfigBinder bind;
  bind.add("paper_min_step_deg", &f.paper_min_step_deg,
           "smallest sigma_R the paper variant accepts, deg (smaller requests get ERR_STEP)");
  bind.add("translation_axes", &f.translation_axes, "translation modes the hand has, letters of 'yz' (Model Q: yz)");
  bind.add("translation_tolerance_m", &f.translation_tolerance_m,
           "deviation along a missing translation axis still counted as reached, m");
  bind.add("weight_z", &f.weight_z, "fast variant: cost per rad of z rotation (>= 0)");
  bind.add("weight_x", &f.weight_x, "fast variant: cost per rad of x rotation (>= 0)");
  bind.add("palm_stroke_deg", &f.palm_stroke_deg, "fast variant: z rotation per grasp of the palm joint, deg");
  bind.add("regrasp_cost", &f.regrasp_cost, "fast variant: cost of one finger-gait regrasp, rad-equivalent (>= 0)");
  bind.add("rot_z_rad_per_s", &f.rot_z_rad_per_s, "nominal yaw speed for waypoint timestamps, rad/s");
  bind.add("rot_x_rad_per_s", &f.rot_x_rad_per_s, "nominal roll speed for waypoint timestamps, rad/s");
  bind.add_to_cli(app);
  try {
    app.parse(argc, argv);
    bind.apply_file();
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const fg::ConfigError& e) {
    FG_LOG_ERROR("configuration: %s", e.what());
    return 2;
  }

  fg::planner::ServiceConfig cfg;
  std::string why;
  if (!make_config(f, &cfg, &why)) {
    FG_LOG_ERROR("configuration: %s", why.c_str());
    return 2;
  }
  std::unique_ptr<fg::planner::PlanService> service;
  try {
    service = std::make_unique<fg::planner::PlanService>(cfg);
  } catch (const std::invalid_argument& e) {
    FG_LOG_ERROR("configuration: %s", e.what());
    return 2;
  }

  if (!fg::apply_rt_priority_flag(rt_priority)) return 2;
  fg::install_shutdown_handlers();
  std::unique_ptr<fg::Bus> bus;
  try {
    bus = std::make_unique<fg::Bus>(f.lcm_url);
  } catch (const fg::BusError& e) {
    FG_LOG_ERROR("cannot open LCM: %s", e.what());
    return 3;  // a dependency could not be opened (docs/ARCHITECTURE.md, exit codes)
  }
  FG_LOG_INFO("serving %s -> %s on %s; config %s", std::string(fg::channels::kPlanRequest).c_str(),
              std::string(fg::channels::kPlan).c_str(), bus->url().c_str(), bind.to_json().dump().c_str());

  fg::planner::PlannerNode node(*bus, *service);

  fg::HealthReporter health(*bus, fglcm::health_t::PROC_PLANNER);
  health.ok();
  int64_t rejected_at_last_period = 0;
  auto next_period = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (!fg::shutdown_requested()) {
    // Requests are answered inside the handler as they arrive; this wait only bounds how long a
    // shutdown request or a health period can go unnoticed.
    bus->wait_for(std::chrono::milliseconds(100));
    if (std::chrono::steady_clock::now() < next_period) continue;
    next_period += std::chrono::seconds(1);
    const fg::planner::ServiceCounts& c = service->counts();
    const int64_t rejected = node.rejected();
    health.set_counts(c.requests, rejected, 0);
    if (rejected > rejected_at_last_period) {
      health.set(fglcm::health_t::SEV_WARN, kHealthBadRequests,
                 "rejected " + std::to_string(rejected - rejected_at_last_period) + " requests in the last second");
    } else {
      health.ok();
    }
    rejected_at_last_period = rejected;
    health.tick(fg::wall_utime());
  }
  const fg::planner::ServiceCounts& c = service->counts();
  FG_LOG_INFO("stopping: %lld requests, %lld ok, %lld bad, %lld undecodable, %lld unreachable, %lld no solution, "
              "%lld replies failed",
              static_cast<long long>(c.requests), static_cast<long long>(c.ok),
              static_cast<long long>(c.bad_request), static_cast<long long>(node.undecodable()),
              static_cast<long long>(c.unreachable), static_cast<long long>(c.no_solution),
              static_cast<long long>(node.replies_failed()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("planner", do_main, argc, argv, 3); }
