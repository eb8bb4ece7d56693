// A multi-modal rotation plan: the three modal rotations (psi about z, theta about x, phi about z) and
// the path enumerated from start to goal every sigma_R with timestamps (Alg. 1 line 13, Fig. 3(d)).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fg/planner/rotation.hpp"

namespace fg::planner {

// The hand's modes (values match plan_t::MODE_*).
enum class Mode : int8_t { kNone = 0, kRotZ = 1, kRotX = 2, kTransY = 3, kTransZ = 4 };

enum class Variant : int8_t { kPaper = 0, kFast = 1 };

const char* to_string(Variant v);
const char* to_string(Mode m);

// How long each mode takes per radian, for the waypoint timestamps. Defaults are the nominal speeds of
// the Model Q modes in simulation (about 90 deg in 6 s for both yaw and roll).
struct PlanTiming {
  double rot_z_rad_per_s = 0.26;  // yaw (palm rotary joint and gaits), rad/s (> 0)
  double rot_x_rad_per_s = 0.26;  // roll (pinch and swing), rad/s (> 0)
};

// Waypoints kept per plan at most; a longer plan keeps every stride-th step (and always the goal).
inline constexpr std::size_t kDefaultMaxWaypoints = 1024;

struct Waypoint {
  double time_s = 0.0;      // from the start of the plan, s
  Quat orientation;         // object orientation after this step (w x y z)
  Mode mode = Mode::kNone;  // mode of the step that leads here (kNone for the start)
};

struct SO3Plan {
  bool found = false;             // false only if the search was exhausted (paper variant)
  Variant variant = Variant::kFast;
  ZxzAngles angles;               // R_goal ~ Rz(phi) Rx(theta) Rz(psi) R_start
  double residual_paper = 0.0;    // dist_R(plan end, goal), rad
  double residual_geodesic = 0.0; // geodesic angle (plan end, goal), rad
  std::vector<Waypoint> waypoints;  // start first, plan end last
  int64_t waypoint_stride = 1;    // plan steps per stored waypoint
  int64_t total_steps = 0;        // steps of size sigma_R (the last of each mode may be shorter)
  std::size_t candidates = 0;     // (psi, theta) pairs tried by the paper search (0 for fast)
};

// Enumerates the path start -> Rz(psi) -> Rx(theta) -> Rz(phi) in steps of `step` rad (the last step of
// each mode is the remainder), mode by mode, skipping zero rotations. Fills plan->waypoints,
// waypoint_stride and total_steps. Keeps at most max_waypoints (>= 2) waypoints. step > 0 (throws
// std::invalid_argument otherwise, or if a rotation would take more than 1e15 steps).
void enumerate_plan(const Quat& start, double step, const PlanTiming& timing, std::size_t max_waypoints,
                    SO3Plan* plan);

}  // namespace fg::planner
