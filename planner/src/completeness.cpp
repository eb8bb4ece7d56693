#include "fg/planner/completeness.hpp"

#include <cmath>
#include <sstream>

namespace fg::planner {

CaseCheck check_plan(const CasePair& c, const SO3Plan& plan, const CompletenessOptions& opt) {
  CaseCheck r;
  if (!plan.found) {
    r.why = "no plan found";
    return r;
  }
  const ZxzAngles& a = plan.angles;
  for (double v : {a.psi, a.theta, a.phi}) {
    if (!std::isfinite(v) || std::abs(v) > kPi + 1e-12) {
      r.why = "angle outside [-pi, pi]";
      return r;
    }
  }
  const Quat end = apply_zxz(a, c.start);
  if (plan.waypoints.empty() || geodesic_distance(plan.waypoints.back().orientation, end) > 1e-9) {
    r.why = "enumerated path does not end at Rz(phi) Rx(theta) Rz(psi) R_start";
    return r;
  }
  if (geodesic_distance(plan.waypoints.front().orientation, c.start) > 1e-12) {
    r.why = "enumerated path does not start at R_start";
    return r;
  }
  if (opt.variant == Variant::kPaper) {
    r.residual = paper_distance(end, c.goal);
    r.ok = r.residual < opt.rho;
  } else {
    r.residual = geodesic_distance(end, c.goal);
    r.ok = r.residual < opt.fast_tolerance;
  }
  if (!r.ok) {
    std::ostringstream ss;
    ss << "residual " << r.residual << " rad not below " << (opt.variant == Variant::kPaper ? opt.rho : opt.fast_tolerance);
    r.why = ss.str();
  }
  return r;
}

CompletenessReport run_completeness(const std::vector<CasePair>& cases, const CompletenessOptions& opt) {
  CompletenessReport rep;
  PaperPlanner paper;
  double sum_rot = 0.0;
  std::size_t ok = 0;
  for (const CasePair& c : cases) {
    const SO3Plan plan = opt.variant == Variant::kPaper ? paper.plan(c.start, c.goal, opt.rho, opt.step)
                                                        : fast_plan(c.start, c.goal, opt.step, opt.fast);
    const CaseCheck chk = check_plan(c, plan, opt);
    ++rep.cases;
    if (chk.ok) {
      ++ok;
      sum_rot += total_rotation(plan.angles);
      rep.max_residual = std::max(rep.max_residual, chk.residual);
    } else {
      ++rep.failures;
      if (rep.examples.size() < 10) rep.examples.push_back(c.label + ": " + chk.why);
    }
  }
  rep.mean_total_rotation = ok > 0 ? sum_rot / static_cast<double>(ok) : 0.0;
  return rep;
}

}  // namespace fg::planner
