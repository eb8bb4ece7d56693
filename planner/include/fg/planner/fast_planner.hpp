// The `fast` variant of SO3Plan: the closed-form z-x-z decomposition of R_goal R_start^T, choosing the
// cheapest of its equivalent solutions. Exact (to rounding, ~1e-15 rad), constant time.
//
// Equivalent solutions: for theta not 0 or pi there are exactly two (wrapped to (-pi, pi]):
// (psi, theta, phi) and (psi + pi, -theta, phi + pi). At theta = 0 only psi + phi is fixed, at theta = pi
// only phi - psi: the whole z rotation then goes into one of the two z actions (psi on ties), since two z
// rotations in a row are one z rotation for the hand.
//
// Cost of a solution: weight_z * (|psi| + |phi|) + weight_x * |theta| plus, for each z rotation, a
// regrasp cost per extra palm stroke: the palm rotary joint turns the object through at most
// palm_stroke_rad per grasp (110 deg range on Model Q), so a z rotation of |a| needs
// ceil(|a| / palm_stroke_rad) - 1 finger-gait regrasps. With the defaults (weights 1, regrasp cost 0)
// the cost is the total rotation |psi| + |theta| + |phi|.
#pragma once

#include "fg/planner/plan.hpp"
#include "fg/planner/rotation.hpp"

namespace fg::planner {

struct FastConfig {
  double weight_z = 1.0;                   // cost per rad of z rotation (>= 0)
  double weight_x = 1.0;                   // cost per rad of x rotation (>= 0)
  double palm_stroke_rad = 110.0 * kDegToRad;  // z rotation per grasp before a regrasp is needed, rad (> 0)
  double regrasp_cost = 0.0;               // cost of one finger-gait regrasp, in rad-equivalents (>= 0)
};

// Cost of a plan under cfg (see the file comment).
double plan_cost(const ZxzAngles& a, const FastConfig& cfg);

// Angles with R_goal = Rz(phi) Rx(theta) Rz(psi) R_start exactly; the cheapest equivalent solution.
ZxzAngles fast_solve(const Quat& start, const Quat& goal, const FastConfig& cfg = {});

// fast_solve plus the enumerated path (every `step` rad, step > 0).
SO3Plan fast_plan(const Quat& start, const Quat& goal, double step, const FastConfig& cfg = {},
                  const PlanTiming& timing = {}, std::size_t max_waypoints = kDefaultMaxWaypoints);

}  // namespace fg::planner
