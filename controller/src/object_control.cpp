#include "fg/controller/object_control.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "fg/common/geometry.hpp"
#include "fg/planner/rotation.hpp"

namespace fg::controller {
namespace {
using CS = fglcm::controller_status_t;
using PT = fglcm::plan_t;
constexpr double kDeg = M_PI / 180.0;

// Every argument is passed as a double (the formats are all %f-style).
template <typename... Args>
std::string fmt(const char* f, Args... args) {
  char buf[320];
  std::snprintf(buf, sizeof buf, f, static_cast<double>(args)...);
  return buf;
}

bool is_rotation(int8_t mode) { return mode == PT::MODE_ROT_Z || mode == PT::MODE_ROT_X; }
bool is_translation(int8_t mode) { return mode == PT::MODE_TRANS_Y || mode == PT::MODE_TRANS_Z; }

}  // namespace

double paper_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return planner::paper_distance(a, b);
}

const char* phase_name(int8_t phase) {
  switch (phase) {
    case CS::PHASE_WAITING: return "waiting";
    case CS::PHASE_GRASPING: return "grasping";
    case CS::PHASE_ORIENT: return "orient";
    case CS::PHASE_RECOVER: return "recover";
    case CS::PHASE_TRANSLATE: return "translate";
    case CS::PHASE_DONE: return "done";
    case CS::PHASE_STOPPED: return "stopped";
    case CS::PHASE_HOLDING: return "holding";
    default: return "?";
  }
}

const char* stop_reason_name(int8_t reason) {
  switch (reason) {
    case CS::STOP_NONE: return "none";
    case CS::STOP_STALE_POSE: return "stale_pose";
    case CS::STOP_LOST_TRACK: return "lost_track";
    case CS::STOP_DROP: return "drop";
    case CS::STOP_PLANNER_SILENT: return "planner_silent";
    case CS::STOP_DRIVER_FAULT: return "driver_fault";
    case CS::STOP_USER: return "user_stop";
    case CS::STOP_TIMEOUT: return "timeout";
    case CS::STOP_PLANNER_ERROR: return "planner_error";
    case CS::STOP_MODE_FAILED: return "mode_failed";
    case CS::STOP_NO_PROGRESS: return "no_progress";
    default: return "?";
  }
}

ObjectControl::ObjectControl(ControlConfig config, std::vector<Goal> goals,
                             std::unique_ptr<modes::ModeExecutor> executor)
    : cfg_(config), goals_(std::move(goals)), exec_(std::move(executor)) {
  if (goals_.empty()) throw std::invalid_argument("ObjectControl: no goal");
  if (!exec_) throw std::invalid_argument("ObjectControl: no mode executor");
  if (!(cfg_.rho > 0) || !(cfg_.tau_r_deg > 0) || !(cfg_.tau_t_mm > 0) || !(cfg_.sigma_min_deg > 0) ||
      cfg_.sigma_max_deg < cfg_.sigma_min_deg || cfg_.lambda < 0 || cfg_.lambda > 1 || !(cfg_.sigma_t_mm > 0) ||
      !(cfg_.planner_step_deg > 0) || cfg_.planner_step_deg > 90 || (cfg_.variant != 0 && cfg_.variant != 1))
    throw std::invalid_argument("ObjectControl: configuration out of range");
  if (cfg_.degenerate_theta_deg < 0 || cfg_.degenerate_theta_deg > 30)
    throw std::invalid_argument("ObjectControl: degenerate_theta_deg must be in [0, 30]");
  if (!(cfg_.reorder_tol_deg >= 0 && cfg_.reorder_tol_deg <= cfg_.tau_r_deg))
    throw std::invalid_argument("ObjectControl: reorder_tol_deg must be in [0, tau_r_deg]");
  if (!(cfg_.reach_tau_r_deg >= cfg_.tau_r_deg && cfg_.reach_tau_r_deg <= 45.0))
    throw std::invalid_argument("ObjectControl: reach_tau_r_deg must be in [tau_r_deg, 45]");
  if (cfg_.min_action_deg < 0 || cfg_.min_action_deg > cfg_.tau_r_deg)
    throw std::invalid_argument("ObjectControl: min_action_deg must be in [0, tau_r_deg]");
  if (!(cfg_.pose_stale_ms > 0) || !(cfg_.status_stale_ms > 0) || !(cfg_.stale_hold_ms >= 0) ||
      cfg_.stale_hold_ms > 10000)
    throw std::invalid_argument("ObjectControl: pose_stale_ms and status_stale_ms must be > 0, stale_hold_ms in [0, 10000]");
  if (cfg_.no_progress_actions < 0 || !(cfg_.progress_deg >= 0) || cfg_.progress_deg > 45 || !(cfg_.progress_mm >= 0) ||
      cfg_.progress_mm > 10)
    throw std::invalid_argument(
        "ObjectControl: no_progress_actions must be >= 0, progress_deg in [0, 45] and progress_mm in [0, 10]");
  if (cfg_.refuse_unholdable_goals) {
    const std::string why = first_far_goal(
        [this](const Goal& g, Eigen::Quaterniond* near) { return exec_->hold_distance(g.orientation, near); },
        "cannot be held: the nearest orientation the modes leave the object held in");
    if (!why.empty()) throw std::invalid_argument(why);
    // Translated once its orientation is reached, and not re-oriented after (Alg. 3): the translation
    // must keep that orientation.
    const bool can_translate = exec_->has_mode(modes::Mode::kTransY) || exec_->has_mode(modes::Mode::kTransZ);
    for (size_t i = 0; i < goals_.size() && !can_translate; ++i) {
      if (translated(goals_[i]))
        throw std::invalid_argument("goal " + std::to_string(i + 1) + " (" + goals_[i].label +
                                    ") has a translation, and the object's gait has no translations");
    }
    const std::string lost = first_far_goal(
        [this](const Goal& g, Eigen::Quaterniond* near) {
          return translated(g) ? exec_->translate_hold_distance(g.orientation, near) : 0.0;
        },
        "has a translation, which loses its orientation: the nearest orientation a translation leaves the object in");
    if (!lost.empty()) {
      const std::string limits = exec_->translate_hold_limits();
      throw std::invalid_argument(limits.empty() ? lost : lost + "; " + limits);
    }
  }
  sigma_rz_ = std::clamp(cfg_.sigma_rz_deg, cfg_.sigma_min_deg, cfg_.sigma_max_deg) * kDeg;
  sigma_rx_ = std::clamp(cfg_.sigma_rx_deg, cfg_.sigma_min_deg, cfg_.sigma_max_deg) * kDeg;
  sigma_t_ = cfg_.sigma_t_mm * 1e-3;
  center_ = Eigen::Vector3d(cfg_.center_x, cfg_.center_y, cfg_.center_z);
}

std::string ObjectControl::unreachable_goal(const Eigen::Quaterniond& start) const {
  const std::string why = first_far_goal(
      [this, &start](const Goal& g, Eigen::Quaterniond* near) { return exec_->reach_distance(start, g.orientation, near); },
      "is out of reach from the start: the nearest orientation the object's modes bring it to");
  if (!why.empty()) {
    const std::string limits = exec_->reach_limits();
    return limits.empty() ? why : why + "; " + limits;
  }
  if (!cfg_.refuse_unholdable_goals) return "";
  const std::string lost = first_far_goal(
      [this, &start](const Goal& g, Eigen::Quaterniond* near) {
        return translated(g) ? exec_->translate_reach_distance(start, g.orientation, near) : 0.0;
      },
      "has a translation, which loses its orientation from this start: where the translation leaves the object");
  const std::string limits = lost.empty() ? "" : exec_->translate_reach_limits();
  return limits.empty() ? lost : lost + "; " + limits;
}

bool ObjectControl::translated(const Goal& g) const {
  // A translation within tau_T of where the grasp leaves the object is never made.
  return g.position || (g.offset && std::hypot(g.offset->y(), g.offset->z()) * 1e3 > cfg_.tau_t_mm);
}

std::string ObjectControl::first_far_goal(
    const std::function<double(const Goal&, Eigen::Quaterniond*)>& distance_to, const char* what) const {
  for (size_t i = 0; i < goals_.size(); ++i) {
    Eigen::Quaterniond near = goals_[i].orientation;
    const double d = distance_to(goals_[i], &near);
    if (!(d <= cfg_.tau_r_deg * kDeg)) {
      char buf[512];
      std::snprintf(buf, sizeof buf, "goal %zu (%s) %s is %.1f deg from it (goal threshold %.1f deg): %.5f,%.5f,%.5f,%.5f",
                    i + 1, goals_[i].label.c_str(), what, d / kDeg, cfg_.tau_r_deg, near.w(), near.x(), near.y(),
                    near.z());
      return buf;
    }
  }
  return "";
}

double ObjectControl::distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) const {
  return cfg_.paper_distance ? controller::paper_distance(a, b) : a.angularDistance(b);
}

Eigen::Vector3d ObjectControl::off_centre(const Eigen::Vector3d& t) const {
  Eigen::Vector3d off = t - center_;
  off.x() = 0.0;
  return off;
}

void ObjectControl::ProgressWatch::reset() {
  best = std::numeric_limits<double>::infinity();
  without = 0;
}

bool ObjectControl::ProgressWatch::stalled(double err, double step, int limit) {
  if (err < best - step) {
    best = err;
    without = 0;
    return false;
  }
  return limit > 0 && ++without >= limit;
}

double& ObjectControl::sigma_for(modes::Mode m) { return m == modes::Mode::kRotX ? sigma_rx_ : sigma_rz_; }

int64_t ObjectControl::exec_time(int64_t t) const {
  int64_t held = old_holds_us_;
  for (const Hold& h : recent_holds_) held += std::clamp<int64_t>(t - h.start, 0, h.end - h.start);
  return t - held;
}

modes::PoseEstimate ObjectControl::to_pose(const fglcm::object_pose_t& p) const {
  modes::PoseEstimate e;
  e.capture_utime = exec_time(p.capture_utime);
  e.position = vec_from(p.position);
  e.orientation = quat_from_wxyz(p.orientation);
  e.quality = p.quality;
  e.valid = p.tracking_state == fglcm::object_pose_t::STATE_TRACKING;
  return e;
}

modes::MotorStatus ObjectControl::to_motors(const fglcm::hand_status_t& s) const {
  modes::MotorStatus m;
  m.utime = exec_time(s.utime);
  for (int i = 0; i < modes::kNumMotors; ++i) {
    m.position[i] = s.present_position[i];
    m.velocity[i] = s.present_velocity[i];
    m.current[i] = s.present_current[i];
    m.hardware_error[i] = s.hardware_error[i];
  }
  m.driver_ok = s.driver_state == fglcm::hand_status_t::DRIVER_OK ||
                s.driver_state == fglcm::hand_status_t::DRIVER_STARTING ||
                s.driver_state == fglcm::hand_status_t::DRIVER_STALE_HOLD;
  return m;
}

void ObjectControl::request_stop(int8_t reason, const std::string& text) {
  if (phase_ == CS::PHASE_DONE || phase_ == CS::PHASE_STOPPED) return;
  phase_ = CS::PHASE_STOPPED;
  stop_reason_ = reason;
  stop_text_ = text;
}

void ObjectControl::stop(int8_t reason, const std::string& text, TickOutput* out) {
  request_stop(reason, text);
  out->events.push_back(std::string("STOP (") + stop_reason_name(reason) + "): " + text);
}

bool ObjectControl::check_safety(const TickInput& in, TickOutput* out) {
  const int64_t now = in.now_utime;
  const double since_start_s = (now - start_utime_) * 1e-6;
  const bool started = phase_ != CS::PHASE_WAITING;
  // Motor status: present, fresh, no fault.
  if (!in.status) {
    if (started || since_start_s > cfg_.startup_timeout_s) {
      stop(CS::STOP_DRIVER_FAULT, "no motor status from the driver", out);
      return false;
    }
    return true;
  }
  const auto& st = *in.status;
  if (st.driver_state == fglcm::hand_status_t::DRIVER_FAULT ||
      st.driver_state == fglcm::hand_status_t::DRIVER_TORQUE_OFF) {
    stop(CS::STOP_DRIVER_FAULT, std::string("driver reports ") +
                                    (st.driver_state == fglcm::hand_status_t::DRIVER_FAULT ? "a fault" : "torque off"),
         out);
    return false;
  }
  for (int i = 0; i < modes::kNumMotors; ++i) {
    if (st.hardware_error[i] != 0) {
      stop(CS::STOP_DRIVER_FAULT, "motor " + std::to_string(i) + " hardware error " + std::to_string(st.hardware_error[i]),
           out);
      return false;
    }
  }
  // Pose: present, fresh, tracking.
  if (!in.pose) {
    if (started || since_start_s > cfg_.startup_timeout_s) {
      stop(CS::STOP_STALE_POSE, "no pose estimate from the tracker", out);
      return false;
    }
    return true;
  }
  std::string why;
  int8_t reason = CS::STOP_NONE;
  if (stale_inputs(in, &why, &reason)) {
    if (!started || cfg_.stale_hold_ms <= 0) {
      if (started || since_start_s > cfg_.startup_timeout_s) {
        stop(reason, why, out);
        return false;
      }
    } else {
      if (hold_start_utime_ < 0) {
        hold_start_utime_ = now;
        hold_text_ = why;
        ++n_holds_;
        out->events.push_back("HOLD: " + why + ": holding the grasp, the action paused");
      }
      const double held_ms = (now - hold_start_utime_) * 1e-3;
      if (held_ms > cfg_.stale_hold_ms) {
        end_hold(now, nullptr);
        stop(reason, why + fmt("; held the grasp %.0f ms waiting for it", held_ms), out);
      }
      return false;
    }
  } else if (hold_start_utime_ >= 0) {
    end_hold(now, out);
  }
  if (phase_ != CS::PHASE_WAITING && phase_ != CS::PHASE_GRASPING && latest_) {
    const double d = (latest_->t - center_).norm();
    if (d * 1e3 > cfg_.drop_distance_mm) {
      stop(CS::STOP_DROP, fmt("object estimated %.1f mm from the grasp centre: left the hand", d * 1e3), out);
      return false;
    }
  }
  if (since_start_s > cfg_.task_timeout_s) {
    stop(CS::STOP_TIMEOUT, fmt("task time limit of %.0f s reached", cfg_.task_timeout_s), out);
    return false;
  }
  if (n_actions_ >= cfg_.max_actions) {
    stop(CS::STOP_TIMEOUT, fmt("action limit of %.0f reached", cfg_.max_actions), out);
    return false;
  }
  return true;
}

double ObjectControl::pose_age_ms(double q) const {
  if (pose_ages_ == 0) return -1.0;
  const double want = std::clamp(q, 0.0, 1.0) * static_cast<double>(pose_ages_);
  int64_t seen = 0;
  for (size_t ms = 0; ms < pose_age_hist_.size(); ++ms) {
    seen += pose_age_hist_[ms];
    if (static_cast<double>(seen) >= want && seen > 0) return static_cast<double>(ms);
  }
  return static_cast<double>(pose_age_hist_.size() - 1);
}

bool ObjectControl::stale_inputs(const TickInput& in, std::string* why, int8_t* reason) const {
  const int64_t now = in.now_utime;
  const bool started = phase_ != CS::PHASE_WAITING;
  // Liveness by capture time of the newest arrival, not by the usable pose: the latter lags by the
  // tracker's latency, so it would notice a dead tracker that much later.
  const int64_t newest_capture = std::max(in.newest_capture_utime, in.pose ? in.pose->capture_utime : 0);
  if (in.pose && (now - newest_capture) * 1e-3 > cfg_.pose_stale_ms) {
    *why = fmt("newest pose is %.0f ms old (captured then)", (now - newest_capture) * 1e-3);
    *reason = CS::STOP_STALE_POSE;
    return true;
  }
  if (started && in.pose && in.pose->tracking_state != fglcm::object_pose_t::STATE_TRACKING) {
    *why = "tracker lost the object";
    *reason = CS::STOP_LOST_TRACK;
    return true;
  }
  if (started && in.status && (now - in.status->utime) * 1e-3 > cfg_.status_stale_ms) {
    *why = fmt("motor status %.0f ms old", (now - in.status->utime) * 1e-3);
    *reason = CS::STOP_DRIVER_FAULT;
    return true;
  }
  return false;
}

void ObjectControl::end_hold(int64_t now, TickOutput* out) {
  const int64_t held = now - hold_start_utime_;
  recent_holds_.push_back(Hold{hold_start_utime_, now});
  hold_start_utime_ = -1;
  hold_time_total_us_ += held;
  longest_hold_us_ = std::max(longest_hold_us_, held);
  // Inputs are never seconds old, so holds that ended long ago are folded into one offset.
  while (!recent_holds_.empty() && now - recent_holds_.front().end > 10000000) {
    old_holds_us_ += recent_holds_.front().end - recent_holds_.front().start;
    recent_holds_.erase(recent_holds_.begin());
  }
  if (out == nullptr) return;
  out->events.push_back(fmt("inputs fresh again after %.0f ms: the action resumes", held * 1e-3));
  // A plan reply that came during the hold was not read: plan again from the fresh estimate.
  if (step_ == Step::kAwaitPlan) step_ = Step::kNeedPlan;
}

void ObjectControl::begin_goal(TickOutput* out) {
  phase_ = CS::PHASE_ORIENT;
  step_ = Step::kNeedPlan;
  rotation_progress_.reset();
  trans_progress_phase_ = -1;
  near_as_reached_ = false;
  rolled_after_translation_ = false;
  refine_steps_ = 0;
  out->events.push_back("goal " + std::to_string(goal_index_ + 1) + "/" + std::to_string(goals_.size()) + ": " +
                        goals_[goal_index_].label);
}

void ObjectControl::request_plan(const Estimate& est, bool translation, const Eigen::Vector3d& target,
                                 TickOutput* out, const Eigen::Quaterniond* aim) {
  fglcm::plan_request_t r{};
  r.utime = 0;  // stamped by the process
  r.request_id = ++request_id_;
  quat_to_wxyz(est.r, r.start_orientation);
  quat_to_wxyz(aim ? *aim : goals_[goal_index_].orientation, r.goal_orientation);
  vec_to(est.t, r.start_position);
  vec_to(target, r.goal_position);
  r.rho = cfg_.rho;
  r.step = cfg_.planner_step_deg * kDeg;
  r.step_translation = translation ? sigma_t_ : 0.0;
  r.variant = static_cast<int8_t>(cfg_.variant);
  out->plan_request = r;
  ++plans_requested_;
  step_ = Step::kAwaitPlan;
}

double ObjectControl::reorder_error(double psi, double theta) {
  const Eigen::Quaterniond x(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond z(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()));
  return (x * z).angularDistance(z * x);
}

void ObjectControl::on_plan(const fglcm::plan_t& plan, const Estimate& est, const TickInput& in, TickOutput* out) {
  ++plan_replies_;
  plan_time_total_us_ += plan.compute_time_us;
  last_plan_time_us_ = plan.compute_time_us;
  if (plan.status == PT::STATUS_BAD_REQUEST) {
    stop(CS::STOP_PLANNER_ERROR, "planner rejected the request (error " + std::to_string(plan.error_code) + ")", out);
    return;
  }
  if (plan.status == PT::STATUS_UNREACHABLE_TRANSLATION) {
    stop(CS::STOP_PLANNER_ERROR, "the goal needs a translation along x, which the Model Q cannot make", out);
    return;
  }
  if (plan.status != PT::STATUS_OK) {
    stop(CS::STOP_PLANNER_ERROR, "planner found no plan (status " + std::to_string(plan.status) + ")", out);
    return;
  }
  const bool want_rotation = phase_ == CS::PHASE_ORIENT;
  int8_t mode = PT::MODE_NONE;
  double magnitude = 0.0;
  // The first action of the plan that is worth taking: a modal rotation smaller than min_action_deg is a
  // residue of the last action (the plan is recomputed after every action), so it is skipped in favour of
  // the next mode; if every action is that small, the largest is taken.
  const double min_size = want_rotation ? cfg_.min_action_deg * kDeg : 1e-9;
  // Near theta = 0 the z-x-z decomposition is ill-conditioned: psi and phi can be large and nearly
  // cancel, and each replan after a psi step returns the opposite phi (seen as yaw actions alternating
  // +-80 deg). Rz(phi) Rx(theta) Rz(psi) ~ Rz(phi + psi) when theta is negligible, so the two yaw
  // actions merge into one.
  // Likewise near theta = +-pi, where Rx(pi) Rz(psi) = Rz(-psi) Rx(pi): the flip goes first and the
  // yaws merge after it, so the plan does not yaw back and forth around a 180 deg roll.
  std::vector<std::pair<int8_t, double>> actions;
  const double degenerate = cfg_.degenerate_theta_deg * kDeg;
  if (want_rotation && std::fabs(plan.theta) < std::min(degenerate, cfg_.tau_r_deg * kDeg)) {
    actions.emplace_back(PT::MODE_ROT_Z, std::remainder(plan.psi + plan.phi, 2.0 * M_PI));
  } else if (want_rotation && M_PI - std::fabs(plan.theta) < degenerate) {
    actions.emplace_back(PT::MODE_ROT_X, plan.theta);
    actions.emplace_back(PT::MODE_ROT_Z, std::remainder(plan.phi - plan.psi, 2.0 * M_PI));
  } else if (want_rotation && reorder_error(plan.psi, plan.theta) <= cfg_.reorder_tol_deg * kDeg) {
    // A first yaw that only lines a small roll's axis up with hand x: Rz(phi) Rx(theta) Rz(psi) is within
    // the tolerance of Rz(phi + psi) Rx(theta), so the roll goes first and the yaws merge after it. Taken
    // first, that yaw's sign followed the estimate's noise (a 3.6 deg roll's axis moves several degrees
    // with 0.3 deg of noise): each replan asked a new small yaw of either sign, and the roll never came.
    actions.emplace_back(PT::MODE_ROT_X, plan.theta);
    actions.emplace_back(PT::MODE_ROT_Z, std::remainder(plan.psi + plan.phi, 2.0 * M_PI));
  } else {
    for (int i = 0; i < plan.num_actions; ++i) actions.emplace_back(plan.action_mode[i], plan.action_magnitude[i]);
  }
  double largest = 0.0;
  int8_t largest_mode = PT::MODE_NONE;
  for (const auto& [m, a] : actions) {
    if (!(want_rotation ? is_rotation(m) : is_translation(m)) || std::fabs(a) <= 1e-9) continue;
    if (std::fabs(a) > std::fabs(largest)) {
      largest = a;
      largest_mode = m;
    }
    if (std::fabs(a) >= min_size) {
      mode = m;
      magnitude = a;
      break;
    }
  }
  if (mode == PT::MODE_NONE && largest_mode != PT::MODE_NONE) {
    mode = largest_mode;
    magnitude = largest;
  }
  if (mode == PT::MODE_NONE) {
    if (want_rotation) {
      stop(CS::STOP_PLANNER_ERROR,
           fmt("plan has no rotation although dist_R to the goal is %.1f deg (paper variant within rho?)",
               distance(goals_[goal_index_].orientation, est.r) / kDeg),
           out);
    } else {
      step_ = Step::kNeedPlan;  // at the target along the reachable axes: the phase check moves on
    }
    return;
  }
  if (want_rotation) {
    const double s = sigma_for(static_cast<modes::Mode>(mode));
    magnitude = std::copysign(std::min(std::fabs(magnitude), s), magnitude);
  }
  start_action(mode, magnitude, est, in, out);
}

void ObjectControl::start_action(int8_t mode, double magnitude, const Estimate& est, const TickInput& in,
                                 TickOutput* out) {
  action_.mode = static_cast<modes::Mode>(mode);
  action_.magnitude = magnitude;
  before_action_ = est;
  active_mode_ = mode;
  ++n_actions_;
  exec_->begin_action(action_, exec_time(in.now_utime), to_pose(*in.pose), to_motors(*in.status));
  step_ = Step::kActing;
  out->events.push_back(std::string("action ") + std::to_string(n_actions_) + ": " +
                        (mode == PT::MODE_ROT_Z   ? "yaw "
                         : mode == PT::MODE_ROT_X ? "roll "
                         : mode == PT::MODE_TRANS_Y ? "y "
                                                  : "z ") +
                        (is_rotation(mode) ? fmt("%+.1f deg", action_.magnitude / kDeg)
                                           : fmt("%+.1f mm", action_.magnitude * 1e3)));
}

void ObjectControl::on_action_done(const Estimate& before, const Estimate& after, TickOutput* out) {
  if (is_rotation(active_mode_)) {
    // Alg. 3 line 10, sigma_R <- sigma_R + lambda (sigma_R - delta), per mode. When the plan's remainder
    // was smaller than sigma_R, the commanded size stands in for sigma_R so a short last step does not
    // inflate the step size.
    const double delta = distance(after.r, before.r);
    double& s = sigma_for(action_.mode);
    const double commanded = std::fabs(action_.magnitude);
    s = std::clamp(s + cfg_.lambda * (commanded - delta), cfg_.sigma_min_deg * kDeg, cfg_.sigma_max_deg * kDeg);
    out->events.push_back(fmt("  measured %.1f deg for %.1f deg; sigma_R now %.1f deg", delta / kDeg, commanded / kDeg,
                              s / kDeg));
    const double err = distance(goals_[goal_index_].orientation, after.r);
    if (rotation_progress_.stalled(err, cfg_.progress_deg * kDeg, cfg_.no_progress_actions)) {
      active_mode_ = PT::MODE_NONE;
      stop(CS::STOP_NO_PROGRESS,
           fmt("no progress toward the goal in %.0f rotations (best %.1f deg, now %.1f deg): outside what the "
               "hand's modes reach?",
               static_cast<double>(rotation_progress_.without), rotation_progress_.best / kDeg, err / kDeg),
           out);
      return;
    }
  } else {
    out->events.push_back(fmt("  moved %.1f mm", (after.t - before.t).norm() * 1e3));
    // Distance to what this translation was for (the target the phase plans toward).
    const Goal& goal = goals_[goal_index_];
    const double err = phase_ == CS::PHASE_TRANSLATE && goal.position ? (*goal.position - after.t).norm()
                                                                       : off_centre(after.t).norm();
    if (trans_progress_phase_ != phase_) {
      trans_progress_phase_ = phase_;
      translation_progress_.reset();
    }
    if (translation_progress_.stalled(err, cfg_.progress_mm * 1e-3, cfg_.no_progress_actions)) {
      active_mode_ = PT::MODE_NONE;
      stop(CS::STOP_NO_PROGRESS,
           fmt("no progress in %.0f translations (best %.1f mm from the target, now %.1f mm): the object does not "
               "move that way any more",
               static_cast<double>(translation_progress_.without), translation_progress_.best * 1e3, err * 1e3),
           out);
      return;
    }
  }
  active_mode_ = PT::MODE_NONE;
  step_ = Step::kNeedPlan;
}

void ObjectControl::run_phase(const TickInput& in, const Estimate& est, TickOutput* out) {
  const Goal& goal = goals_[goal_index_];
  switch (step_) {
    case Step::kAwaitPlan: {
      if (in.plan && in.plan->request_id == request_id_) {
        on_plan(*in.plan, est, in, out);
      } else if ((in.now_utime - request_utime_) * 1e-3 > cfg_.plan_timeout_ms) {
        stop(CS::STOP_PLANNER_SILENT, fmt("no plan reply within %.0f ms", cfg_.plan_timeout_ms), out);
      }
      return;
    }
    case Step::kActing: {
      const auto r = exec_->step(exec_time(in.now_utime), to_pose(*in.pose), to_motors(*in.status));
      last_command_ = r.command;
      have_command_ = true;
      exec_phase_ = r.phase;
      if (r.status == modes::Status::kFailed) {
        stop(CS::STOP_MODE_FAILED, "mode action failed: " + r.failure, out);
      } else if (r.status == modes::Status::kDone) {
        action_end_utime_ = in.now_utime;
        step_ = Step::kSettling;
      }
      return;
    }
    case Step::kSettling: {
      if (est.capture_utime >= action_end_utime_ + static_cast<int64_t>(cfg_.settle_ms * 1e3)) {
        on_action_done(*before_action_, est, out);
      }
      return;
    }
    case Step::kNeedPlan:
      break;
  }
  // kNeedPlan: decide what the next action is for, then ask for a plan.
  const double err_r = distance(goal.orientation, est.r);
  // Recovery looks at y and z only: the Model Q cannot translate along x (paper, Sec. VI).
  const Eigen::Vector3d off = off_centre(est.t);
  if (phase_ == CS::PHASE_RECOVER) {
    // Leave recovery a little inside tau_T (hysteresis), so the next rotation does not re-enter at once.
    if (off.norm() * 1e3 <= 0.6 * cfg_.recovery_tau_mm) {
      phase_ = CS::PHASE_ORIENT;
      out->events.push_back("recovered");
    } else {
      Eigen::Vector3d target = center_;
      target.x() = est.t.x();
      request_plan(est, true, target, out);
      return;
    }
  }
  if (phase_ == CS::PHASE_ORIENT) {
    if (err_r > cfg_.tau_r_deg * kDeg && !near_as_reached_) {
      const bool can_translate = exec_->has_mode(modes::Mode::kTransY) || exec_->has_mode(modes::Mode::kTransZ);
      if (off.norm() * 1e3 > cfg_.recovery_tau_mm && !can_translate && !recovery_skip_said_) {
        // The duck's and the bunny's gaits have none: asked, the action failed (mode_failed) on the spot.
        recovery_skip_said_ = true;
        out->events.push_back(fmt("object %.1f mm from the workspace centre: no recovery, the gait has no translations",
                                  off.norm() * 1e3));
      }
      if (off.norm() * 1e3 > cfg_.recovery_tau_mm && can_translate) {
        phase_ = CS::PHASE_RECOVER;
        trans_progress_phase_ = -1;  // a fresh recovery counts its progress afresh
        ++n_recoveries_;
        out->events.push_back(fmt("recovery: object %.1f mm from the workspace centre", off.norm() * 1e3));
        Eigen::Vector3d target = center_;
        target.x() = est.t.x();
        request_plan(est, true, target, out);
        return;
      }
      if (!exec_->reach_limits().empty()) {
        // A gait without a mode the goal needs (no rolls: the truck, duck and bunny) aims at the nearest
        // orientation it reaches from here, the estimate turned about hand z. Planned to the goal, the
        // few degrees the grasp tilts such an object gave z-x-z plans a roll it cannot make, and a first
        // yaw of up to 90 deg for a 30 deg goal (past the palm's range: mode_failed, 8 of 12 random yaw
        // goals within 45 deg of the start).
        Eigen::Quaterniond aim;
        exec_->reach_distance(est.r, goal.orientation, &aim);
        if (distance(aim, est.r) <= cfg_.tau_r_deg * kDeg && err_r <= cfg_.reach_tau_r_deg * kDeg) {
          near_as_reached_ = true;  // on to the translation, if any, and the goal's end
        } else if (distance(aim, est.r) <= cfg_.tau_r_deg * kDeg) {
          stop(CS::STOP_PLANNER_ERROR,
               fmt("the goal is %.1f deg off (threshold %.1f deg, %.1f where the rest is out of the gait's reach), "
                   "and the nearest orientation the modes reach from here is %.1f deg from it",
                   err_r / kDeg, cfg_.tau_r_deg, cfg_.reach_tau_r_deg, distance(aim, goal.orientation) / kDeg) +
                   " and within the threshold of where the object is: the rest (a tilt the grasp gave it, or a yaw "
                   "past the palm's range) is out of the gait's reach (" +
                   exec_->reach_limits() + ")",
               out);
          return;
        } else {
          request_plan(est, false, est.t, out, &aim);
          return;
        }
      } else {
        request_plan(est, false, est.t, out);
        return;
      }
    }
    if (goal.offset && !goal.position) {
      // A translation from the workspace centre: resolved now, x where the object is (not controlled).
      Eigen::Vector3d p = center_ + *goal.offset;
      p.x() = est.t.x();
      goals_[goal_index_].position = p;
      out->events.push_back(fmt("translation goal: y %.1f z %.1f mm from the workspace centre", goal.offset->y() * 1e3,
                                goal.offset->z() * 1e3));
    }
    if (goal.position) {
      phase_ = CS::PHASE_TRANSLATE;
      out->events.push_back(fmt("orientation reached (%.1f deg): translating", err_r / kDeg));
    }
  }
  if (phase_ == CS::PHASE_TRANSLATE) {
    const double err_t = (*goal.position - est.t).norm();
    // A roll in place is to follow (below): it moves the object a little (1.5-2.4 mm, the squaring in
    // the light pinch), and a translation after it would undo it, so the translation goes closer first.
    const bool roll_next = err_r > cfg_.tau_r_deg * kDeg && cfg_.roll_after_translation &&
                           !rolled_after_translation_ && exec_->rolls_in_place();
    // (At most kRefineSteps translations for that: one that cannot get closer still gets its roll.)
    constexpr int kRefineSteps = 3;
    const bool refine = roll_next && err_t * 1e3 > cfg_.tau_t_before_roll_mm && refine_steps_ < kRefineSteps;
    if (err_t * 1e3 > cfg_.tau_t_mm || refine) {
      if (err_t * 1e3 <= cfg_.tau_t_mm) ++refine_steps_;
      request_plan(est, true, *goal.position, out);
      return;
    }
    if (roll_next) {
      // Once, in place: the y translation tilts a cube about hand x as it goes (3-4's differential), and
      // a plan from here would recover to the centre first. The rest of the error about x is asked as
      // one roll; the mode library takes it out where the object is held (controller/modes/README.md).
      rolled_after_translation_ = true;
      const Eigen::AngleAxisd d((goal.orientation * est.r.inverse()).normalized());
      const double about_x = d.angle() * d.axis().x();
      out->events.push_back(fmt("the translation left the orientation %.1f deg off: a roll of %+.1f deg in place",
                                err_r / kDeg, about_x / kDeg));
      start_action(PT::MODE_ROT_X, about_x, est, in, out);
      return;
    }
  }
  // Goal reached.
  ++goals_reached_;
  if (near_as_reached_ && err_r > cfg_.tau_r_deg * kDeg) {
    out->events.push_back(fmt("goal reached as near as the gait reaches: %.1f deg (the nearest orientation it reaches "
                              "is within %.1f deg, the goal within %.1f; the rest is out of its reach: ",
                              err_r / kDeg, cfg_.tau_r_deg, cfg_.reach_tau_r_deg) +
                          exec_->reach_limits() + ") (" + goal.label + ")");
  } else if (err_r > cfg_.tau_r_deg * kDeg) {
    // Alg. 3 translates last and does not re-orient: say so rather than claim the orientation too.
    out->events.push_back(fmt("goal reached in position; the translation left the orientation %.1f deg off "
                              "(above the %.1f deg threshold; Alg. 3 does not re-orient after it)",
                              err_r / kDeg, cfg_.tau_r_deg) +
                          " (" + goal.label + ")");
  } else {
    out->events.push_back(fmt("goal reached: %.1f deg", err_r / kDeg) + " (" + goal.label + ")");
  }
  if (goal_index_ + 1 < goals_.size()) {
    ++goal_index_;
    begin_goal(out);
  } else {
    phase_ = CS::PHASE_DONE;
    out->events.push_back("task done");
  }
}

TickOutput ObjectControl::tick(const TickInput& in) {
  TickOutput out;
  ++tick_count_;
  if (start_utime_ < 0) start_utime_ = in.now_utime;
  if (in.pose && in.pose->tracking_state == fglcm::object_pose_t::STATE_TRACKING) {
    latest_ = Estimate{quat_from_wxyz(in.pose->orientation), vec_from(in.pose->position), in.pose->capture_utime};
  }
  const bool finished_before = phase_ == CS::PHASE_DONE || phase_ == CS::PHASE_STOPPED;
  if (!finished_before && phase_ != CS::PHASE_WAITING && in.pose) {
    const int64_t age = in.now_utime - std::max(in.newest_capture_utime, in.pose->capture_utime);
    if (age >= 0) {
      const auto bin = static_cast<size_t>(std::min<int64_t>(age / 1000, static_cast<int64_t>(pose_age_hist_.size()) - 1));
      ++pose_age_hist_[bin];
      ++pose_ages_;
      pose_age_max_us_ = std::max(pose_age_max_us_, age);
    }
  }
  if (!finished_before) {
    if (check_safety(in, &out)) {
      if (phase_ == CS::PHASE_WAITING && in.status && in.pose &&
          in.pose->tracking_state == fglcm::object_pose_t::STATE_TRACKING) {
        exec_->begin_grasp(exec_time(in.now_utime), to_pose(*in.pose), to_motors(*in.status));
        phase_ = CS::PHASE_GRASPING;
        out.events.push_back("grasping");
      }
      if (phase_ == CS::PHASE_GRASPING) {
        const auto r = exec_->step(exec_time(in.now_utime), to_pose(*in.pose), to_motors(*in.status));
        last_command_ = r.command;
        have_command_ = true;
        exec_phase_ = r.phase;
        if (r.status == modes::Status::kFailed) {
          stop(CS::STOP_MODE_FAILED, "grasp failed: " + r.failure, &out);
        } else if (r.status == modes::Status::kDone && latest_) {
          if (cfg_.center_from_grasp) center_ = latest_->t;
          out.events.push_back(fmt("grasped at (%.1f, %.1f, %.1f) mm", center_.x() * 1e3, center_.y() * 1e3,
                                   center_.z() * 1e3));
          begin_goal(&out);
        }
      } else if (phase_ != CS::PHASE_WAITING && latest_) {
        run_phase(in, *latest_, &out);
      }
    }
  }
  if (out.plan_request) request_utime_ = in.now_utime;
  // Between actions and after a stop the last command stands (it holds the grasp force); before the first
  // executor command, nothing is sent.
  if (have_command_) {
    out.command = last_command_;
    out.send_command = true;
  } else if (in.status && phase_ == CS::PHASE_STOPPED) {
    out.command = exec_->hold(to_motors(*in.status));
    out.send_command = true;
  }
  out.finished = phase_ == CS::PHASE_DONE || phase_ == CS::PHASE_STOPPED;
  fill_status(in, &out);
  return out;
}

void ObjectControl::fill_status(const TickInput& in, TickOutput* out) {
  auto& s = out->status;
  s.utime = in.now_utime;
  s.tick = tick_count_;
  s.phase = holding() && phase_ != CS::PHASE_STOPPED ? CS::PHASE_HOLDING : phase_;
  s.active_mode = active_mode_;
  const Goal& goal = goals_[std::min(goal_index_, goals_.size() - 1)];
  if (latest_) {
    s.err_rot = paper_distance(goal.orientation, latest_->r);
    s.err_rot_geodesic = goal.orientation.angularDistance(latest_->r);
    if (phase_ == CS::PHASE_RECOVER) {
      s.err_pos = (latest_->t - center_).norm();
    } else if (goal.position) {
      s.err_pos = (*goal.position - latest_->t).norm();
    } else {
      s.err_pos = (latest_->t - center_).norm();
    }
  }
  s.sigma_r = active_mode_ == PT::MODE_ROT_X ? sigma_rx_ : sigma_rz_;
  s.sigma_t = sigma_t_;
  s.n_actions = n_actions_;
  s.n_regrasps = exec_->regrasps();
  s.n_recoveries = n_recoveries_;
  s.plans_requested = plans_requested_;
  s.last_plan_time_us = last_plan_time_us_;
  s.goal_index = static_cast<int16_t>(goal_index_);
  s.stop_reason = stop_reason_;
  status_ = s;
}

}  // namespace fg::controller
