#include "fg/planner/fast_planner.hpp"

#include <cmath>

namespace fg::planner {

namespace {

// Below this theta (or pi - theta), rad, the decomposition is treated as gimbal-locked: the error of
// doing so is at most this angle, far inside the 1e-6 rad exactness target.
constexpr double kLockTheta = 1e-9;

double z_cost(double a, const FastConfig& cfg) {
  const double m = std::abs(a);
  double c = cfg.weight_z * m;
  if (cfg.regrasp_cost > 0.0 && m > 0.0) {
    const double strokes = std::ceil(m / cfg.palm_stroke_rad - 1e-12);
    c += cfg.regrasp_cost * std::max(0.0, strokes - 1.0);
  }
  return c;
}

}  // namespace

double plan_cost(const ZxzAngles& a, const FastConfig& cfg) {
  return z_cost(a.psi, cfg) + cfg.weight_x * std::abs(a.theta) + z_cost(a.phi, cfg);
}

ZxzAngles fast_solve(const Quat& start, const Quat& goal, const FastConfig& cfg) {
  // q = qz(phi) qx(theta) qz(psi) = (C cos s, S cos d, S sin d, C sin s) with C = cos(theta/2),
  // S = sin(theta/2), s = (phi + psi)/2, d = (phi - psi)/2. Reading s and d with atan2 keeps full
  // precision for every theta (a matrix-based z-x-z extraction loses digits near theta = 0 and pi).
  const Quat q = goal.normalized() * start.normalized().conjugate();
  const double cw = std::hypot(q.w(), q.z());
  const double sx = std::hypot(q.x(), q.y());
  const double theta = 2.0 * std::atan2(sx, cw);  // [0, pi]

  if (theta < kLockTheta || theta > kPi - kLockTheta) {
    const bool at_zero = theta < kLockTheta;
    // theta = 0: D = Rz(psi + phi); theta = pi: D = Rz(phi - psi) Rx(pi).
    const double z_total = at_zero ? wrap_angle(2.0 * std::atan2(q.z(), q.w()))
                                   : wrap_angle(2.0 * std::atan2(q.y(), q.x()));
    ZxzAngles a;
    a.theta = at_zero ? 0.0 : kPi;
    // Both z actions cost the same per rad, so the whole z rotation goes into psi (executed first).
    // At theta = pi the x rotation separates the two z actions, so with a regrasp cost an even split
    // (same total rotation, fewer palm strokes each) is cheaper.
    a.psi = at_zero ? z_total : -z_total;
    a.phi = 0.0;
    if (!at_zero && cfg.regrasp_cost > 0.0) {
      ZxzAngles split{-0.5 * z_total, kPi, 0.5 * z_total};
      if (plan_cost(split, cfg) < plan_cost(a, cfg)) a = split;
    }
    return a;
  }

  const double s = std::atan2(q.z(), q.w());
  const double d = std::atan2(q.y(), q.x());
  ZxzAngles a{wrap_angle(s - d), theta, wrap_angle(s + d)};
  ZxzAngles b{wrap_angle(a.psi + kPi), -theta, wrap_angle(a.phi + kPi)};
  return plan_cost(b, cfg) < plan_cost(a, cfg) ? b : a;
}

SO3Plan fast_plan(const Quat& start, const Quat& goal, double step, const FastConfig& cfg,
                  const PlanTiming& timing, std::size_t max_waypoints) {
  SO3Plan plan;
  plan.variant = Variant::kFast;
  plan.angles = fast_solve(start, goal, cfg);
  plan.found = true;
  enumerate_plan(start, step, timing, max_waypoints, &plan);
  const Quat end = plan.waypoints.back().orientation;
  plan.residual_geodesic = geodesic_distance(end, goal);
  plan.residual_paper = paper_distance(end, goal);
  return plan;
}

}  // namespace fg::planner
