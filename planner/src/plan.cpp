#include "fg/planner/plan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fg::planner {

const char* to_string(Variant v) { return v == Variant::kPaper ? "paper" : "fast"; }

const char* to_string(Mode m) {
  switch (m) {
    case Mode::kNone: return "none";
    case Mode::kRotZ: return "rot_z";
    case Mode::kRotX: return "rot_x";
    case Mode::kTransY: return "trans_y";
    case Mode::kTransZ: return "trans_z";
  }
  return "unknown";
}

namespace {

struct Segment {
  Mode mode;
  double angle;     // signed, rad
  int64_t steps;    // ceil(|angle| / step)
  Quat from;        // orientation at the segment start
  double t0;        // time at the segment start, s
  double rate;      // rad/s
};

// Steps needed for |angle|; a remainder below 1e-9 of a step is rounding, not a step of its own.
int64_t steps_for(double angle, double step) {
  const double n = std::abs(angle) / step;
  if (n > 1e15) throw std::invalid_argument("enumerate_plan: step too small for the rotation");
  return static_cast<int64_t>(std::ceil(n - 1e-9));
}

}  // namespace

void enumerate_plan(const Quat& start, double step, const PlanTiming& timing, std::size_t max_waypoints,
                    SO3Plan* plan) {
  if (!(step > 0.0) || max_waypoints < 2 || !(timing.rot_z_rad_per_s > 0.0) || !(timing.rot_x_rad_per_s > 0.0))
    throw std::invalid_argument("enumerate_plan: step, rates must be > 0 and max_waypoints >= 2");
  const ZxzAngles& a = plan->angles;
  const Quat q0 = start.normalized();

  Segment segs[3];
  int nseg = 0;
  Quat cur = q0;
  double t = 0.0;
  const struct { Mode mode; double angle; } order[3] = {
      {Mode::kRotZ, a.psi}, {Mode::kRotX, a.theta}, {Mode::kRotZ, a.phi}};
  for (const auto& o : order) {
    const int64_t n = steps_for(o.angle, step);
    if (n == 0) continue;
    const double rate = o.mode == Mode::kRotX ? timing.rot_x_rad_per_s : timing.rot_z_rad_per_s;
    segs[nseg++] = Segment{o.mode, o.angle, n, cur, t, rate};
    cur = (o.mode == Mode::kRotX ? quat_x(o.angle) : quat_z(o.angle)) * cur;
    t += std::abs(o.angle) / rate;
  }
  int64_t total = 0;
  for (int i = 0; i < nseg; ++i) total += segs[i].steps;

  const auto max_wp = static_cast<int64_t>(std::min<std::size_t>(max_waypoints, std::size_t{1} << 40));
  const int64_t stride = total + 1 <= max_wp ? 1 : (total + max_wp - 2) / (max_wp - 1);
  plan->total_steps = total;
  plan->waypoint_stride = stride;
  plan->waypoints.clear();
  plan->waypoints.reserve(static_cast<std::size_t>(total / stride + 2));
  plan->waypoints.push_back(Waypoint{0.0, q0, Mode::kNone});

  // Global step k (1..total) lies in segment i at local step j. Within a segment each stored waypoint is
  // the previous one turned by a fixed stride rotation (one quaternion product, no trigonometry; drift
  // stays near 1e-15 rad); the segment's end is computed exactly from its start, so nothing accumulates
  // from one mode to the next.
  int64_t seg_first = 0;  // global index of the segment's first step minus one
  for (int i = 0; i < nseg; ++i) {
    const Segment& s = segs[i];
    const bool about_x = s.mode == Mode::kRotX;
    const double sign = s.angle < 0.0 ? -1.0 : 1.0;
    const int64_t k_end = seg_first + s.steps;
    const int64_t k_first = ((seg_first / stride) + 1) * stride;  // first stored index after the segment start
    const double dt = step / s.rate;
    if (k_first < k_end) {
      const int64_t j0 = k_first - seg_first;
      const double a0 = sign * static_cast<double>(j0) * step;
      const double a_stride = sign * static_cast<double>(stride) * step;
      const Quat q_stride = about_x ? quat_x(a_stride) : quat_z(a_stride);
      Quat q = (about_x ? quat_x(a0) : quat_z(a0)) * s.from;
      for (int64_t j = j0; j < s.steps; j += stride) {
        plan->waypoints.push_back(Waypoint{s.t0 + static_cast<double>(j) * dt, q, s.mode});
        q = q_stride * q;
      }
    }
    if (k_end % stride == 0) {
      const Quat end_q = (about_x ? quat_x(s.angle) : quat_z(s.angle)) * s.from;
      plan->waypoints.push_back(Waypoint{s.t0 + std::abs(s.angle) / s.rate, end_q, s.mode});
    }
    seg_first = k_end;
  }
  if (total % stride != 0) {
    // The goal itself is always the last waypoint.
    const Segment& s = segs[nseg - 1];
    const Quat rq = s.mode == Mode::kRotX ? quat_x(s.angle) : quat_z(s.angle);
    plan->waypoints.push_back(Waypoint{s.t0 + std::abs(s.angle) / s.rate, rq * s.from, s.mode});
  }
}

}  // namespace fg::planner
