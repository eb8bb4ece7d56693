// Field-level checks for every message type: finite numbers, ranges, enum values, unit quaternions.
// Each returns true if the message may be used, else false with a reason in *why (if non-null).
// SafeSubscriber applies these before a message reaches any process logic.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "fglcm/camera_preview_t.hpp"
#include "fglcm/controller_status_t.hpp"
#include "fglcm/hand_command_t.hpp"
#include "fglcm/hand_status_t.hpp"
#include "fglcm/health_t.hpp"
#include "fglcm/object_pose_t.hpp"
#include "fglcm/perturbation_t.hpp"
#include "fglcm/plan_request_t.hpp"
#include "fglcm/plan_t.hpp"
#include "fglcm/sim_ack_t.hpp"
#include "fglcm/sim_clock_t.hpp"
#include "fglcm/sim_truth_t.hpp"
#include "fglcm/task_goal_t.hpp"

namespace fg {

// Tolerance on |q| - 1 for a quaternion to count as a unit quaternion.
inline constexpr double kUnitQuatTol = 1e-3;
// Goal positions beyond this many radians are garbage, not a command (a motor has a few turns of travel).
inline constexpr double kMaxMotorGoalRad = 100.0;
inline constexpr double kMaxCurrentA = 10.0;
inline constexpr double kMaxPerturbForceN = 20.0;
inline constexpr double kMaxPerturbTorqueNm = 1.0;
inline constexpr double kMaxPerturbDurationS = 2.0;

bool all_finite(const double* v, int n);
bool is_unit_quaternion(const double q[4], double tol = kUnitQuatTol);

bool validate(const fglcm::hand_command_t& m, std::string* why);
bool validate(const fglcm::hand_status_t& m, std::string* why);
bool validate(const fglcm::object_pose_t& m, std::string* why);
bool validate(const fglcm::sim_truth_t& m, std::string* why);
// Structural check only (it decoded): the planner answers a bad request with an error reply, so it must
// see it; plan_request_error() gives the planner's verdict.
bool validate(const fglcm::plan_request_t& m, std::string* why);
bool validate(const fglcm::plan_t& m, std::string* why);
bool validate(const fglcm::task_goal_t& m, std::string* why);
bool validate(const fglcm::controller_status_t& m, std::string* why);
bool validate(const fglcm::perturbation_t& m, std::string* why);
bool validate(const fglcm::health_t& m, std::string* why);
bool validate(const fglcm::sim_clock_t& m, std::string* why);
bool validate(const fglcm::sim_ack_t& m, std::string* why);
bool validate(const fglcm::camera_preview_t& m, std::string* why);

// The planner's verdict on a request: plan_t::ERR_NONE or the first ERR_* that applies.
int8_t plan_request_error(const fglcm::plan_request_t& m, std::string* why);

}  // namespace fg
