// The completeness check of the acceptance: every plan of the paper variant must end within rho
// of the goal by dist_R, every plan of the fast variant within 1e-6 rad by the geodesic angle. The check
// recomputes the plan's end from the returned angles (R_end = Rz(phi) Rx(theta) Rz(psi) R_start), not
// from the planner's own residual, and checks that the enumerated path ends there too.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "fg/planner/cases.hpp"
#include "fg/planner/fast_planner.hpp"
#include "fg/planner/paper_planner.hpp"

namespace fg::planner {

struct CompletenessOptions {
  Variant variant = Variant::kFast;
  double rho = 0.2;                    // rad
  double step = 1.0 * kDegToRad;       // sigma_R, rad
  double fast_tolerance = 1e-6;        // geodesic, rad
  FastConfig fast;
};

struct CaseCheck {
  bool ok = false;
  double residual = 0.0;  // dist_R (paper) or geodesic angle (fast) of R_end to the goal, rad
  std::string why;        // empty if ok
};

CaseCheck check_plan(const CasePair& c, const SO3Plan& plan, const CompletenessOptions& opt);

struct CompletenessReport {
  std::size_t cases = 0;
  std::size_t failures = 0;
  double max_residual = 0.0;          // rad, over the successful plans
  double mean_total_rotation = 0.0;   // mean |psi|+|theta|+|phi| over the successful plans, rad
  std::vector<std::string> examples;  // the first failures, with their case labels
};

CompletenessReport run_completeness(const std::vector<CasePair>& cases, const CompletenessOptions& opt);

}  // namespace fg::planner
