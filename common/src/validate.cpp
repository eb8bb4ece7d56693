#include "fg/common/validate.hpp"

#include <cmath>

namespace fg {
namespace {

bool fail(std::string* why, const std::string& text) {
  if (why != nullptr) *why = text;
  return false;
}
template <size_t N>
bool finite(const double (&v)[N]) {
  return all_finite(v, static_cast<int>(N));
}
template <size_t N, size_t M>
bool finite(const double (&v)[N][M]) {
  return all_finite(&v[0][0], static_cast<int>(N * M));
}
bool finite(double v) { return std::isfinite(v); }

}  // namespace

bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

bool is_unit_quaternion(const double q[4], double tol) {
  if (!all_finite(q, 4)) return false;
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return std::fabs(n - 1.0) <= tol;
}

bool validate(const fglcm::hand_command_t& m, std::string* why) {
  if (m.seq < 0) return fail(why, "negative seq");
  if (!finite(m.goal_position) || !finite(m.current_limit) || !finite(m.profile_velocity))
    return fail(why, "non-finite field");
  for (int i = 0; i < fglcm::hand_command_t::NUM_MOTORS; ++i) {
    if (std::fabs(m.goal_position[i]) > kMaxMotorGoalRad)
      return fail(why, "goal_position[" + std::to_string(i) + "] beyond +-100 rad");
    if (m.current_limit[i] < 0.0 || m.current_limit[i] > kMaxCurrentA)
      return fail(why, "current_limit[" + std::to_string(i) + "] outside [0, 10] A");
    if (m.profile_velocity[i] < 0.0) return fail(why, "negative profile_velocity");
  }
  return true;
}

bool validate(const fglcm::hand_status_t& m, std::string* why) {
  if (!finite(m.present_position) || !finite(m.present_velocity) || !finite(m.present_current) ||
      !finite(m.bus_rate_hz))
    return fail(why, "non-finite field");
  if (m.driver_state < fglcm::hand_status_t::DRIVER_OK || m.driver_state > fglcm::hand_status_t::DRIVER_STARTING)
    return fail(why, "unknown driver_state " + std::to_string(m.driver_state));
  if (m.seq < 0) return fail(why, "negative seq");
  return true;
}

bool validate(const fglcm::object_pose_t& m, std::string* why) {
  if (m.tracking_state < fglcm::object_pose_t::STATE_INITIALIZING ||
      m.tracking_state > fglcm::object_pose_t::STATE_REINIT)
    return fail(why, "unknown tracking_state " + std::to_string(m.tracking_state));
  if (!finite(m.position) || !finite(m.orientation) || !finite(m.quality) || !finite(m.residual_mm))
    return fail(why, "non-finite field");
  if (m.tracking_state == fglcm::object_pose_t::STATE_TRACKING && !is_unit_quaternion(m.orientation))
    return fail(why, "orientation is not a unit quaternion");
  if (m.quality < 0.0 || m.quality > 1.0) return fail(why, "quality outside [0, 1]");
  if (m.capture_utime > m.utime) return fail(why, "capture_utime after publish utime");
  return true;
}

bool validate(const fglcm::sim_truth_t& m, std::string* why) {
  if (m.num_geoms < 0 || m.num_geoms > fglcm::sim_truth_t::MAX_GEOMS)
    return fail(why, "num_geoms " + std::to_string(m.num_geoms) + " outside [0, MAX_GEOMS]");
  if (!finite(m.object_position) || !finite(m.object_orientation) || !finite(m.object_linvel) ||
      !finite(m.object_angvel))
    return fail(why, "non-finite object state");
  if (!is_unit_quaternion(m.object_orientation)) return fail(why, "object orientation not unit");
  for (int i = 0; i < m.num_geoms; ++i) {
    if (!all_finite(m.geom_size[i], 3) || !all_finite(m.geom_position[i], 3) ||
        !is_unit_quaternion(m.geom_orientation[i]))
      return fail(why, "geom " + std::to_string(i) + " has a non-finite or non-unit pose");
  }
  return true;
}

bool validate(const fglcm::plan_request_t& /*m*/, std::string* /*why*/) { return true; }

int8_t plan_request_error(const fglcm::plan_request_t& m, std::string* why) {
  using P = fglcm::plan_t;
  if (!finite(m.start_orientation) || !finite(m.goal_orientation) || !finite(m.start_position) ||
      !finite(m.goal_position) || !finite(m.rho) || !finite(m.step) || !finite(m.step_translation)) {
    fail(why, "non-finite field");
    return P::ERR_NONFINITE;
  }
  if (!is_unit_quaternion(m.start_orientation) || !is_unit_quaternion(m.goal_orientation)) {
    fail(why, "orientation is not a unit quaternion");
    return P::ERR_QUATERNION;
  }
  if (m.rho <= 0.0) {
    fail(why, "rho must be > 0");
    return P::ERR_RHO;
  }
  if (m.step <= 0.0 || m.step > M_PI / 2) {
    fail(why, "step must be in (0, pi/2]");
    return P::ERR_STEP;
  }
  if (m.variant != fglcm::plan_request_t::VARIANT_PAPER && m.variant != fglcm::plan_request_t::VARIANT_FAST) {
    fail(why, "unknown variant " + std::to_string(m.variant));
    return P::ERR_VARIANT;
  }
  if (m.step_translation < 0.0) {
    fail(why, "step_translation must be >= 0");
    return P::ERR_STEP_TRANSLATION;
  }
  return P::ERR_NONE;
}

bool validate(const fglcm::plan_t& m, std::string* why) {
  if (m.num_actions < 0 || m.num_actions > 4) return fail(why, "num_actions outside [0, 4]");
  if (m.num_waypoints < 0 || m.num_waypoints > fglcm::plan_t::MAX_WAYPOINTS)
    return fail(why, "num_waypoints outside [0, MAX_WAYPOINTS]");
  if (!finite(m.psi) || !finite(m.theta) || !finite(m.phi) || !finite(m.action_magnitude) ||
      !finite(m.compute_time_us) || !finite(m.residual))
    return fail(why, "non-finite field");
  for (int i = 0; i < m.num_actions; ++i) {
    if (m.action_mode[i] < fglcm::plan_t::MODE_NONE || m.action_mode[i] > fglcm::plan_t::MODE_TRANS_Z)
      return fail(why, "unknown action mode");
  }
  for (int i = 0; i < m.num_waypoints; ++i) {
    if (!all_finite(m.waypoint_orientation[i], 4)) return fail(why, "non-finite waypoint");
  }
  return true;
}

bool validate(const fglcm::task_goal_t& m, std::string* why) {
  if (!finite(m.orientation) || !finite(m.position) || !finite(m.tolerance_rot) || !finite(m.tolerance_pos))
    return fail(why, "non-finite field");
  if (!is_unit_quaternion(m.orientation)) return fail(why, "orientation is not a unit quaternion");
  if (m.tolerance_rot <= 0.0 || m.tolerance_pos <= 0.0) return fail(why, "tolerances must be > 0");
  if (m.goal_count < 1 || m.goal_index < 0 || m.goal_index >= m.goal_count)
    return fail(why, "goal_index/goal_count inconsistent");
  if (m.face < -1 || m.face > 5) return fail(why, "face outside -1..5");
  return true;
}

bool validate(const fglcm::controller_status_t& m, std::string* why) {
  if (m.phase < fglcm::controller_status_t::PHASE_WAITING || m.phase > fglcm::controller_status_t::PHASE_HOLDING)
    return fail(why, "unknown phase");
  if (!finite(m.sigma_r) || !finite(m.sigma_t) || !finite(m.last_plan_time_us)) return fail(why, "non-finite field");
  return true;
}

bool validate(const fglcm::perturbation_t& m, std::string* why) {
  if (!finite(m.force) || !finite(m.torque) || !finite(m.duration)) return fail(why, "non-finite field");
  const double f = std::sqrt(m.force[0] * m.force[0] + m.force[1] * m.force[1] + m.force[2] * m.force[2]);
  const double t = std::sqrt(m.torque[0] * m.torque[0] + m.torque[1] * m.torque[1] + m.torque[2] * m.torque[2]);
  if (f > kMaxPerturbForceN) return fail(why, "force above 20 N");
  if (t > kMaxPerturbTorqueNm) return fail(why, "torque above 1 N m");
  if (m.duration <= 0.0 || m.duration > kMaxPerturbDurationS) return fail(why, "duration outside (0, 2] s");
  return true;
}

bool validate(const fglcm::health_t& m, std::string* why) {
  if (m.process < fglcm::health_t::PROC_SIM_DRIVER || m.process > fglcm::health_t::PROC_TOOL)
    return fail(why, "unknown process");
  if (m.severity < fglcm::health_t::SEV_OK || m.severity > fglcm::health_t::SEV_FATAL)
    return fail(why, "unknown severity");
  if (!finite(m.uptime)) return fail(why, "non-finite uptime");
  return true;
}

bool validate(const fglcm::sim_clock_t& m, std::string* why) {
  if (m.utime < 0 || m.tick < 0) return fail(why, "negative time or tick");
  if (m.next_utime <= m.utime) return fail(why, "next_utime not after utime");
  return true;
}

bool validate(const fglcm::sim_ack_t& m, std::string* why) {
  if (m.participant < fglcm::health_t::PROC_SIM_DRIVER || m.participant > fglcm::health_t::PROC_TOOL)
    return fail(why, "unknown participant");
  if (m.tick < 0 || m.utime < 0) return fail(why, "negative time or tick");
  if (m.next_due_utime < m.utime) return fail(why, "next_due_utime before utime");
  return true;
}

bool validate(const fglcm::camera_preview_t& m, std::string* why) {
  if (!finite(m.est_position) || !finite(m.est_orientation)) return fail(why, "non-finite estimate");
  return true;
}

}  // namespace fg
