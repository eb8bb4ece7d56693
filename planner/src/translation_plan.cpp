#include "fg/planner/translation_plan.hpp"

#include <cmath>
#include <stdexcept>

namespace fg::planner {

const char* to_string(TranslationStatus s) {
  switch (s) {
    case TranslationStatus::kStep: return "step";
    case TranslationStatus::kAtGoal: return "at_goal";
    case TranslationStatus::kUnreachable: return "unreachable";
  }
  return "unknown";
}

TranslationPlan translation_plan(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, double sigma_t,
                                 const TranslationConfig& cfg) {
  if (!start.allFinite() || !goal.allFinite() || !std::isfinite(sigma_t))
    throw std::invalid_argument("translation_plan: non-finite input");
  if (sigma_t < 0.0) throw std::invalid_argument("translation_plan: sigma_T must be >= 0");

  TranslationPlan plan;
  plan.target = start;
  const Eigen::Vector3d gamma = goal - start;  // Alg. 2 lines 1-3

  // A goal off along a missing axis cannot be reached by any sequence of steps.
  double worst_missing = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (!cfg.available[i] && std::abs(gamma[i]) > cfg.unreachable_tolerance_m &&
        std::abs(gamma[i]) > worst_missing) {
      worst_missing = std::abs(gamma[i]);
      plan.missing_axis = i;
      plan.missing_m = gamma[i];
    }
  }
  if (plan.missing_axis >= 0) {
    plan.status = TranslationStatus::kUnreachable;
    return plan;
  }

  // Alg. 2 line 5: the direction of maximum deviation, among the axes the hand has.
  int best = -1;
  for (int i = 0; i < 3; ++i) {
    if (!cfg.available[i]) continue;
    if (best < 0 || std::abs(gamma[i]) > std::abs(gamma[best])) best = i;
  }
  if (best < 0 || gamma[best] == 0.0 || sigma_t == 0.0) {
    plan.status = TranslationStatus::kAtGoal;
    return plan;
  }
  const double mag = cfg.clamp_to_goal ? std::min(sigma_t, std::abs(gamma[best])) : sigma_t;
  plan.status = TranslationStatus::kStep;
  plan.axis = best;
  plan.delta = std::copysign(mag, gamma[best]);  // lines 7, 9, 11: T + sgn(gamma) sigma_T
  plan.target[best] += plan.delta;
  return plan;
}

}  // namespace fg::planner
