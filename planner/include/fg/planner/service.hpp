// The planner service without its transport: turns one plan_request_t into one plan_t.
//
// Validation: fg::plan_request_error (non-finite field, non-unit quaternion, rho <= 0, step outside
// (0, pi/2], unknown variant, step_translation < 0), plus this planner's own limit: the paper variant
// searches a |Sigma|^2 grid, so a paper request with step < paper_min_step_rad is answered ERR_STEP
// instead of stalling the service, and any request with step < min_step_rad (1e-6 rad: a plan of more
// than ~10 million steps) is answered ERR_STEP too. Every rejected request gets a STATUS_BAD_REQUEST reply with its
// error_code and is counted.
//
// A good request gets Alg. 1 (the requested variant) and, if step_translation > 0, Alg. 2:
//   status OK                       rotation actions (psi z, theta x, phi z; zero ones left out), then
//                                   the translation step if any (none when already at the goal)
//   status UNREACHABLE_TRANSLATION  the goal needs a translation along an axis the hand lacks; the
//                                   rotation part of the reply is still valid, no translation action
//   status NO_SOLUTION              the paper search was exhausted (never seen: the planner is complete)
// The waypoints are the path enumerated every sigma_R (every waypoint_stride-th step if it is longer
// than MAX_WAYPOINTS), start and plan end included.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "fg/planner/fast_planner.hpp"
#include "fg/planner/paper_planner.hpp"
#include "fg/planner/plan.hpp"
#include "fg/planner/translation_plan.hpp"
#include "fglcm/plan_request_t.hpp"
#include "fglcm/plan_t.hpp"

namespace fg::planner {

struct ServiceConfig {
  double paper_min_step_rad = 0.5 * kDegToRad;  // smallest sigma_R the paper variant accepts, rad
  double min_step_rad = 1e-6;  // smallest sigma_R any variant accepts, rad (keeps waypoint_stride in int16)
  FastConfig fast;
  TranslationConfig translation;
  PlanTiming timing;
};

struct ServiceCounts {
  int64_t requests = 0;      // requests handled (all of them)
  int64_t ok = 0;            // STATUS_OK replies
  int64_t bad_request = 0;   // STATUS_BAD_REQUEST replies
  int64_t no_solution = 0;   // STATUS_NO_SOLUTION replies
  int64_t unreachable = 0;   // STATUS_UNREACHABLE_TRANSLATION replies
  int64_t internal_errors = 0;  // exceptions caught while planning (answered NO_SOLUTION)
  std::array<int64_t, 7> by_error{};  // bad requests per plan_t::ERR_* code
};

class PlanService {
 public:
  // Throws std::invalid_argument on a configuration out of range (or an x translation axis, which
  // plan_t cannot express).
  explicit PlanService(ServiceConfig cfg = {});

  // Answers `req` in *reply (every field is written). utime_now: the reply's utime, microseconds.
  // Never throws.
  void handle(const fglcm::plan_request_t& req, int64_t utime_now, fglcm::plan_t* reply);

  const ServiceCounts& counts() const { return counts_; }
  const std::string& last_error() const { return last_error_; }
  const ServiceConfig& config() const { return cfg_; }

  // The request's error code (plan_t::ERR_*) under this service's limits; ERR_NONE if it may be planned.
  int8_t request_error(const fglcm::plan_request_t& req, std::string* why) const;

 private:
  void plan_into(const fglcm::plan_request_t& req, fglcm::plan_t* reply);

  ServiceConfig cfg_;
  PaperPlanner paper_;
  ServiceCounts counts_;
  std::string last_error_;
};

}  // namespace fg::planner
