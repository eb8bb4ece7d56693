#include "fg/planner/service.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "fg/common/validate.hpp"

namespace fg::planner {

namespace {

using fglcm::plan_request_t;
using fglcm::plan_t;

Quat quat_of(const double q[4]) { return Quat(q[0], q[1], q[2], q[3]).normalized(); }

void add_action(plan_t* r, int8_t mode, double magnitude) {
  r->action_mode[r->num_actions] = mode;
  r->action_magnitude[r->num_actions] = magnitude;
  ++r->num_actions;
}

}  // namespace

PlanService::PlanService(ServiceConfig cfg) : cfg_(cfg) {
  if (cfg_.translation.available[0])
    throw std::invalid_argument("PlanService: plan_t has no x translation mode; the hand's axes must be y/z");
  if (!(cfg_.paper_min_step_rad > 0.0) || !(cfg_.min_step_rad >= 1e-9) || !(cfg_.timing.rot_z_rad_per_s > 0.0) ||
      !(cfg_.timing.rot_x_rad_per_s > 0.0) || !(cfg_.fast.weight_z >= 0.0) || !(cfg_.fast.weight_x >= 0.0) ||
      !(cfg_.fast.palm_stroke_rad > 0.0) || !(cfg_.fast.regrasp_cost >= 0.0) ||
      !(cfg_.translation.unreachable_tolerance_m >= 0.0))
    throw std::invalid_argument("PlanService: a configuration value is out of range");
}

int8_t PlanService::request_error(const plan_request_t& req, std::string* why) const {
  const int8_t err = fg::plan_request_error(req, why);
  if (err != plan_t::ERR_NONE) return err;
  if (req.step < cfg_.min_step_rad) {
    if (why) *why = "step below " + std::to_string(cfg_.min_step_rad) + " rad";
    return plan_t::ERR_STEP;
  }
  if (req.variant == plan_request_t::VARIANT_PAPER && req.step < cfg_.paper_min_step_rad) {
    if (why)
      *why = "paper variant needs step >= " + std::to_string(cfg_.paper_min_step_rad) + " rad (got " +
             std::to_string(req.step) + ")";
    return plan_t::ERR_STEP;
  }
  return plan_t::ERR_NONE;
}

void PlanService::handle(const plan_request_t& req, int64_t utime_now, plan_t* reply) {
  const auto t0 = std::chrono::steady_clock::now();
  *reply = plan_t{};
  reply->utime = utime_now;
  reply->request_id = req.request_id;
  reply->waypoint_stride = 1;
  ++counts_.requests;

  std::string why;
  const int8_t err = request_error(req, &why);
  if (err != plan_t::ERR_NONE) {
    reply->status = plan_t::STATUS_BAD_REQUEST;
    reply->error_code = err;
    ++counts_.bad_request;
    if (err >= 0 && err < static_cast<int8_t>(counts_.by_error.size())) ++counts_.by_error[err];
    last_error_ = "request " + std::to_string(req.request_id) + ": " + why;
  } else {
    try {
      plan_into(req, reply);
    } catch (const std::exception& e) {
      // Validated input should never get here; answer rather than die.
      const int64_t id = reply->request_id;
      *reply = plan_t{};
      reply->utime = utime_now;
      reply->request_id = id;
      reply->status = plan_t::STATUS_NO_SOLUTION;
      ++counts_.internal_errors;
      last_error_ = std::string("planner error: ") + e.what();
    }
    switch (reply->status) {
      case plan_t::STATUS_OK: ++counts_.ok; break;
      case plan_t::STATUS_NO_SOLUTION: ++counts_.no_solution; break;
      case plan_t::STATUS_UNREACHABLE_TRANSLATION: ++counts_.unreachable; break;
      default: break;
    }
  }
  reply->compute_time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

void PlanService::plan_into(const plan_request_t& req, plan_t* reply) {
  const Quat start = quat_of(req.start_orientation);
  const Quat goal = quat_of(req.goal_orientation);
  const std::size_t max_wp = static_cast<std::size_t>(plan_t::MAX_WAYPOINTS);
  const SO3Plan plan = req.variant == plan_request_t::VARIANT_PAPER
                           ? paper_.plan(start, goal, req.rho, req.step, cfg_.timing, max_wp)
                           : fast_plan(start, goal, req.step, cfg_.fast, cfg_.timing, max_wp);
  reply->residual = plan.residual_paper;
  if (!plan.found) {
    reply->status = plan_t::STATUS_NO_SOLUTION;
    last_error_ = "request " + std::to_string(req.request_id) + ": paper search exhausted";
    return;
  }
  reply->status = plan_t::STATUS_OK;
  reply->psi = plan.angles.psi;
  reply->theta = plan.angles.theta;
  reply->phi = plan.angles.phi;
  if (plan.angles.psi != 0.0) add_action(reply, plan_t::MODE_ROT_Z, plan.angles.psi);
  if (plan.angles.theta != 0.0) add_action(reply, plan_t::MODE_ROT_X, plan.angles.theta);
  if (plan.angles.phi != 0.0) add_action(reply, plan_t::MODE_ROT_Z, plan.angles.phi);

  reply->num_waypoints = static_cast<int16_t>(plan.waypoints.size());
  reply->waypoint_stride = static_cast<int16_t>(std::min<int64_t>(plan.waypoint_stride, 32767));
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const Waypoint& w = plan.waypoints[i];
    reply->waypoint_orientation[i][0] = w.orientation.w();
    reply->waypoint_orientation[i][1] = w.orientation.x();
    reply->waypoint_orientation[i][2] = w.orientation.y();
    reply->waypoint_orientation[i][3] = w.orientation.z();
    reply->waypoint_mode[i] = static_cast<int8_t>(w.mode);
  }

  if (req.step_translation > 0.0) {
    const Eigen::Vector3d ts(req.start_position[0], req.start_position[1], req.start_position[2]);
    const Eigen::Vector3d tg(req.goal_position[0], req.goal_position[1], req.goal_position[2]);
    const TranslationPlan tp = translation_plan(ts, tg, req.step_translation, cfg_.translation);
    if (tp.status == TranslationStatus::kUnreachable) {
      reply->status = plan_t::STATUS_UNREACHABLE_TRANSLATION;
      last_error_ = "request " + std::to_string(req.request_id) + ": goal is " + std::to_string(tp.missing_m) +
                    " m off along axis " + "xyz"[tp.missing_axis] + ", which the hand cannot translate";
    } else if (tp.status == TranslationStatus::kStep) {
      if (tp.axis == 1) add_action(reply, plan_t::MODE_TRANS_Y, tp.delta);
      else if (tp.axis == 2) add_action(reply, plan_t::MODE_TRANS_Z, tp.delta);
      else throw std::logic_error("translation along x: plan_t has no MODE_TRANS_X");
    }
  }
}

}  // namespace fg::planner
