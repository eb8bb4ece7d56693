#include "fg/modes/model_q_executor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

namespace fg::modes {

namespace {

constexpr int kPair = 0;
constexpr int kF3 = 1;
constexpr int kF4 = 2;
constexpr int kPalm = 3;

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

const char* to_string(GraspState g) {
  switch (g) {
    case GraspState::kOpen: return "open";
    case GraspState::kPair: return "pair";
    case GraspState::kFingers: return "fingers";
    case GraspState::kBoth: return "both";
  }
  return "?";
}

ModelQExecutor::ModelQExecutor(const ObjectModel& object, const GaitConfig& config)
    : object_(object), cfg_(config), axle_z_(config.axle_z), axle_light_z_(config.axle_z_light) {
  pinch_drag_[0] = cfg_.pinch_drag;
  pinch_drag_[1] = cfg_.pinch_drag_light;
  swing_gain_ = cfg_.swing_gain;
  for (int i = 0; i < kNumMotors; ++i) cmd_.torque_enable[i] = true;
  set_pair(cfg_.pair_open, cfg_.pair_current, cfg_.pair_speed);
  set_fingers(cfg_.finger_open, cfg_.finger_open, cfg_.finger_current, cfg_.finger_open_speed);
  set_palm(0.0);
}

static std::string fmt(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof(buf), f, ap);
  va_end(ap);
  return buf;
}

double ModelQExecutor::finger_current() const {
  if (job_ == Job::kRoll && cfg_.roll_by_fingers) return cfg_.finger_roll_current;
  return job_ == Job::kYaw && cfg_.finger_light_current > 0.0 ? cfg_.finger_light_current : cfg_.finger_current;
}

void ModelQExecutor::trace(const std::string& what) const {
  if (trace_) trace_(fmt("%.3f ", 1e-6 * static_cast<double>(now_)) + what);
}

// ---------------------------------------------------------------------------------------------------
// Inputs

bool ModelQExecutor::accept_pose(const PoseEstimate& pose) {
  if (!pose.valid) return false;  // the tracker says it is not tracking: no data, not a bad input
  const Eigen::Vector4d qc = pose.orientation.coeffs();
  const double qn = qc.norm();
  if (!finite3(pose.position) || !qc.allFinite() || std::abs(qn - 1.0) > 0.01 ||
      pose.position.norm() > 1.0 || pose.capture_utime <= 0 || !std::isfinite(pose.quality)) {
    ++rejects_.bad_pose;
    return false;
  }
  PoseSample s;
  s.utime = pose.capture_utime;
  s.orientation = Eigen::Quaterniond(qc / qn);
  s.com = pose.position + s.orientation * object_.com_in_object;
  if (history_.add(s)) last_valid_pose_ = now_;
  return true;
}

bool ModelQExecutor::accept_motors(const MotorStatus& motors) {
  for (int i = 0; i < kNumMotors; ++i) {
    if (!std::isfinite(motors.position[i]) || !std::isfinite(motors.velocity[i]) ||
        !std::isfinite(motors.current[i])) {
      ++rejects_.bad_status;
      return false;
    }
  }
  motors_ = motors;
  have_motors_ = true;
  return true;
}

void ModelQExecutor::fail(const std::string& why) {
  if (failed_) return;
  failed_ = true;
  busy_ = false;
  failure_ = why;
  phases_.clear();
  phase_entered_ = false;
  // Keep the grasp: freeze the palm where it is, keep every other goal.
  if (have_motors_) set_palm(motors_.position[kPalm]);
}

void ModelQExecutor::resettle_or_fail(const std::string& why) {
  // Not for a cube the push has lifted above the axle (resettle_min_depth).
  const bool lifted = have_pose() && com().z() > axle_z_ - cfg_.resettle_min_depth;
  if (job_ != Job::kYaw || yaw_resettles_ >= cfg_.regrasp_tilt_resettles || lifted) {
    if (job_ == Job::kYaw && lifted && trace_) {
      trace(fmt("resettle: the cube is %.1f mm above the pinch axle: no", 1e3 * (com().z() - axle_z_)));
    }
    fail(why);
    return;
  }
  ++yaw_resettles_;
  yaw_resettle_ = true;
  if (trace_) trace(why + ": the stroke undone, settle again (" + std::to_string(yaw_resettles_) + ")");
  // Called from the running phase's tick, the first of the queue: the phases after it go.
  if (phases_.size() > 1) phases_.erase(phases_.begin() + 1, phases_.end());
}

// ---------------------------------------------------------------------------------------------------
// Interface

void ModelQExecutor::begin_grasp(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors) {
  start(Job::kGrasp, utime, pose, motors);
}

void ModelQExecutor::begin_settle(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors) {
  start(Job::kSettle, utime, pose, motors);
}

void ModelQExecutor::begin_handover(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors) {
  start(Job::kHandover, utime, pose, motors);
}

void ModelQExecutor::begin_action(const Action& action, int64_t utime, const PoseEstimate& pose,
                                  const MotorStatus& motors) {
  Job job = Job::kNone;
  std::string why;
  const bool finite = std::isfinite(action.magnitude);
  switch (action.mode) {
    case Mode::kRotZ: job = Job::kYaw; break;
    case Mode::kRotX: job = Job::kRoll; break;
    case Mode::kTransY: job = Job::kTransY; break;
    case Mode::kTransZ: job = Job::kTransZ; break;
    default: why = "unknown or empty mode " + std::to_string(static_cast<int>(action.mode)); break;
  }
  if (why.empty() && !finite) why = "non-finite magnitude";
  if (why.empty()) {
    const bool rot = job == Job::kYaw || job == Job::kRoll;
    const double lim = rot ? cfg_.max_rotation : cfg_.max_translation;
    if (std::abs(action.magnitude) > lim) {
      std::ostringstream os;
      os << "magnitude " << action.magnitude << (rot ? " rad" : " m") << " beyond +-" << lim;
      why = os.str();
    }
  }
  if (why.empty() && grasp_ == GraspState::kOpen) why = "no grasp: call begin_grasp first";
  if (!why.empty()) {
    ++rejects_.bad_action;
    now_ = utime;
    failed_ = false;
    fail("invalid action: " + why);
    return;
  }
  // A valid action this object's gait cannot do without dropping it: refused before anything moves.
  if (job == Job::kRoll && !cfg_.can_roll) {
    why = "rolls";
  } else if ((job == Job::kTransY || job == Job::kTransZ) && !cfg_.can_translate) {
    why = "translations (fingers 3-4 cannot hold it alone)";
  } else if (job == Job::kYaw && !cfg_.can_regrasp && std::isfinite(motors.position[kPalm]) &&
             std::abs(motors.position[kPalm] + action.magnitude) > cfg_.palm_limit + cfg_.palm_tol) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "yaw regrasps (palm at %.1f deg, %+.1f deg more is past its %.0f deg limit)",
                  motors.position[kPalm] * 180 / M_PI, action.magnitude * 180 / M_PI, cfg_.palm_limit * 180 / M_PI);
    why = buf;
  }
  if (!why.empty()) {
    now_ = utime;
    failed_ = false;
    fail("not with the " + object_.name + ": its gait has no " + why + " that keep it in the hand");
    return;
  }
  // Off centre along 1-2's axle (x drifts with the pinch and no mode recentres it), 3-4 would take the
  // object off centre for a translation and it pivots out (take_max_offset).
  if ((job == Job::kTransY || job == Job::kTransZ) && have_pose() && std::abs(com().x()) > cfg_.take_max_offset) {
    now_ = utime;
    failed_ = false;
    fail(fmt("the object is %.1f mm off centre along 1-2's axle (x), where no mode recentres it: 3-4 would take it "
             "off centre for the %s step", 1e3 * com().x(), job == Job::kTransY ? "y" : "z"));
    return;
  }
  action_ = action;
  start(job, utime, pose, motors);
}

void ModelQExecutor::start(Job job, int64_t utime, const PoseEstimate& pose, const MotorStatus& motors) {
  dt_ = 0.0;
  now_ = utime;
  accept_motors(motors);
  accept_pose(pose);
  if (last_valid_pose_ == 0) last_valid_pose_ = now_;
  job_ = job;
  busy_ = true;
  failed_ = false;
  failure_.clear();
  phases_.clear();
  phase_entered_ = false;
  stage_ = 0;
  measured_ = false;
  cycles_ = 0;
  progress_ = 0.0;
  square_retreats_ = 0;
  floor_stops_at_start_ = floor_stops_;
  yaw_resettles_ = 0;
  yaw_resettle_ = false;
  if (have_pose()) {
    checkpoint_q_ = orientation();
    start_com_ = com();
  }
  if (job == Job::kRoll) {
    const double a = std::abs(action_.magnitude);
    max_cycles_ = cfg_.roll_by_fingers
                      ? 3 + static_cast<int>(std::ceil(a / cfg_.finger_roll_min_stroke))
                      : std::max(1, static_cast<int>(std::ceil(a / cfg_.roll_max_step - 1e-9)));
    stalls_ = 0;
  }
}

StepResult ModelQExecutor::step(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors) {
  dt_ = std::clamp(1e-6 * static_cast<double>(utime - now_), 0.0, 0.1);
  now_ = utime;
  accept_motors(motors);
  accept_pose(pose);
  StepResult r;
  if (busy_) {
    if (!have_motors_) {
      fail("no valid motor status");
    } else if (!motors_.driver_ok) {
      fail("motor driver not ok");
    } else {
      for (int i = 0; i < kNumMotors; ++i) {
        if (motors_.hardware_error[i] != 0) fail("motor " + std::to_string(i) + " hardware error");
      }
    }
    if (busy_ && 1e-6 * static_cast<double>(now_ - last_valid_pose_) > cfg_.pose_timeout_s) {
      fail("no valid pose estimate for more than " + std::to_string(cfg_.pose_timeout_s) + " s (object lost?)");
    }
    if (busy_ && have_pose() && grasp_ != GraspState::kOpen && (job_ != Job::kGrasp || stage_ >= 2) &&
        history_.latest().com.z() < axle_z_ - cfg_.drop_depth) {
      fail("object dropped (centre of mass far below the grasp)");
    }
  }
  int guard = 0;
  while (busy_ && guard++ < 16) {
    if (phases_.empty()) {
      if (!plan_next()) {
        if (!measured_) {
          // Every job ends with fresh estimates of the result (the tracker lags the motion).
          measured_ = true;
          Phase m;
          m.name = "measure";
          m.max_s = 1.0;
          m.enter = [this] { measure_from_ = now_; };
          m.tick = [this] {
            return history_.count_since(measure_from_) >= static_cast<std::size_t>(cfg_.pose_window);
          };
          phases_.push_back(std::move(m));
          continue;
        }
        busy_ = false;
        job_ = Job::kNone;
        phase_name_ = "done";
        break;
      }
      if (phases_.empty()) continue;
    }
    Phase& ph = phases_.front();
    if (!phase_entered_) {
      phase_entered_ = true;
      phase_start_ = now_;
      phase_name_ = ph.name;
      if (ph.enter) ph.enter();
      if (!busy_) break;
    }
    const double elapsed = 1e-6 * static_cast<double>(now_ - phase_start_);
    const bool done = ph.tick ? ph.tick() : true;
    if (!busy_) break;
    if (done && elapsed >= ph.min_s) {
      if (trace_) {
        const Eigen::Vector3d c = have_pose() ? com() : Eigen::Vector3d::Zero();
        const Eigen::Quaterniond q = have_pose() ? orientation() : Eigen::Quaterniond::Identity();
        const Eigen::Vector2d tilt = tilt_about_xy(q);  // 0 0: sitting square
        trace(fmt("end %s after %.2f s (est. com x %.1f y %.1f z %.1f mm, yaw %.1f roll %.1f deg, tilt x %.1f y %.1f deg)",
                  ph.name.c_str(), elapsed, 1e3 * c.x(), 1e3 * c.y(), 1e3 * c.z(),
                  twist_angle(q, Eigen::Vector3d::UnitZ()) * 180 / M_PI, twist_angle(q, Eigen::Vector3d::UnitX()) * 180 / M_PI,
                  tilt.x() * 180 / M_PI, tilt.y() * 180 / M_PI));
      }
      phases_.pop_front();
      phase_entered_ = false;
      continue;
    }
    if (elapsed >= ph.max_s) {
      if (trace_) {
        trace(fmt("TIMEOUT %s after %.2f s (last servo error y %.2f z %.2f mm)", ph.name.c_str(), elapsed,
                  1e3 * servo_err_.x(), 1e3 * servo_err_.y()));
      }
      if (ph.timeout_fails) {
        fail(ph.name + ": timed out after " + std::to_string(ph.max_s) + " s");
        break;
      }
      phases_.pop_front();
      phase_entered_ = false;
      continue;
    }
    break;  // this phase needs more ticks
  }
  r.command = cmd_;
  r.phase = phase_name_;
  if (failed_) {
    r.status = Status::kFailed;
    r.failure = failure_;
    r.phase = "failed";
  } else {
    r.status = busy_ ? Status::kRunning : Status::kDone;
  }
  return r;
}

MotorCommand ModelQExecutor::hold(const MotorStatus& motors) const {
  MotorCommand c = cmd_;
  if (std::isfinite(motors.position[kPalm])) c.goal_position[kPalm] = motors.position[kPalm];
  return c;
}

// ---------------------------------------------------------------------------------------------------
// Measurements

Eigen::Vector3d ModelQExecutor::com() const {
  return history_.mean_com(static_cast<std::size_t>(cfg_.pose_window));
}

Eigen::Quaterniond ModelQExecutor::orientation() const {
  return history_.mean_orientation(static_cast<std::size_t>(cfg_.pose_window));
}

namespace {
// The body axis lying most nearly in the plane of hand axes (a, b): its angle in that plane, measured
// from a toward b, wrapped to the object's face period (+-period/2).
double planar_residual(const Eigen::Matrix3d& R, int a, int b, double period) {
  int best = 0;
  double best_h = -1.0;
  for (int c = 0; c < 3; ++c) {
    const double h = std::hypot(R(a, c), R(b, c));
    if (h > best_h) {
      best_h = h;
      best = c;
    }
  }
  const double angle = std::atan2(R(b, best), R(a, best));
  return angle - period * std::round(angle / period);
}
}  // namespace

namespace {
// The cube's 24 symmetries: the signed permutation matrices of determinant +1.
const std::vector<Eigen::Matrix3d>& cube_symmetries() {
  static const std::vector<Eigen::Matrix3d> kAll = [] {
    std::vector<Eigen::Matrix3d> all;
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& pm : perms) {
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        for (int i = 0; i < 3; ++i) S(pm[i], i) = (signs >> i) & 1 ? -1.0 : 1.0;
        if (S.determinant() > 0.0) all.push_back(S);
      }
    }
    return all;
  }();
  return kAll;
}
}  // namespace

double cube_hold_distance(const Eigen::Quaterniond& orientation, double roll_band, Eigen::Quaterniond* nearest) {
  const Eigen::Matrix3d R = orientation.normalized().toRotationMatrix();
  double best = std::numeric_limits<double>::infinity();
  Eigen::Matrix3d best_near = R;
  for (const Eigen::Matrix3d& S : cube_symmetries()) {
    // M = R S = Rz(yaw) Ry(pitch) Rx(roll), extrinsic X-Y-Z.
    const Eigen::Matrix3d M = R * S;
    const double pitch = std::asin(std::clamp(-M(2, 0), -1.0, 1.0));
    const double roll = std::atan2(M(2, 1), M(2, 2));
    const double yaw = std::atan2(M(1, 0), M(0, 0));
    const double excess = std::max(0.0, std::abs(roll) - roll_band);
    const double d = std::hypot(pitch, excess);
    if (d < best) {
      best = d;
      const double kept = std::clamp(roll, -roll_band, roll_band);
      best_near = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(kept, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix() *
                  S.transpose();
    }
  }
  if (nearest) *nearest = Eigen::Quaterniond(best_near).normalized();
  return best;
}

double cube_square_distance(const Eigen::Quaterniond& orientation, Eigen::Quaterniond* nearest) {
  const Eigen::Quaterniond R = orientation.normalized();
  double best = std::numeric_limits<double>::infinity();
  Eigen::Quaterniond best_near = R;
  for (const Eigen::Matrix3d& S : cube_symmetries()) {
    // The square orientation N with N S = I: each body axis along a hand axis.
    const Eigen::Quaterniond N(Eigen::Matrix3d(S.transpose()));
    const double d = R.angularDistance(N);
    if (d < best) {
      best = d;
      best_near = N;
    }
  }
  if (nearest) *nearest = best_near.normalized();
  return best;
}

double ModelQExecutor::translate_hold_distance(const Eigen::Quaterniond& orientation,
                                               Eigen::Quaterniond* nearest) const {
  if (object_.yaw_period <= 0.0) return ModeExecutor::translate_hold_distance(orientation, nearest);
  return cube_square_distance(orientation, nearest);
}

std::string ModelQExecutor::translate_hold_limits() const {
  if (object_.yaw_period <= 0.0) return "";
  return "a y or z step ends with the " + object_.name +
         " in 3-4's hold, the palm at zero and the object square to their pads, so a goal with a translation "
         "must be square to the hand (a face down, yawed a multiple of 90 deg)";
}

double ModelQExecutor::hold_distance(const Eigen::Quaterniond& orientation, Eigen::Quaterniond* nearest) const {
  if (object_.yaw_period <= 0.0) return ModeExecutor::hold_distance(orientation, nearest);
  return cube_hold_distance(orientation, cfg_.goal_roll_band, nearest);
}

double ModelQExecutor::reach_distance(const Eigen::Quaterniond& start, const Eigen::Quaterniond& goal,
                                      Eigen::Quaterniond* nearest) const {
  if (cfg_.can_roll) return hold_distance(goal, nearest);
  // goal = Rz(theta) * swing * start, the swing about an axis in the x-y plane: the nearest reachable
  // orientation is the start turned by theta (clamped to the palm's range without regrasps), and its
  // distance from the goal that swing's angle (or more, when clamped).
  const Eigen::Quaterniond d = (goal * start.inverse()).normalized();
  double theta = std::remainder(2.0 * std::atan2(d.z(), d.w()), 2.0 * M_PI);
  if (!cfg_.can_regrasp) theta = std::clamp(theta, -cfg_.palm_limit, cfg_.palm_limit);
  const Eigen::Quaterniond reach = (Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ())) * start).normalized();
  if (nearest) *nearest = reach;
  return reach.angularDistance(goal);
}

double ModelQExecutor::translate_reach_distance(const Eigen::Quaterniond& start, const Eigen::Quaterniond& goal,
                                                Eigen::Quaterniond* nearest) const {
  if (object_.yaw_period > 0.0 || cfg_.can_regrasp || !cfg_.translate_palm_back) {
    return translate_hold_distance(goal, nearest);
  }
  // Without yaw regrasps the palm angle at the goal is the goal's yaw from the start. A step turns the
  // palm back to zero (1-2 pinching, the object with it) when it is turned more than palm_back_before_take:
  // a goal within that keeps its orientation, one past it loses all of that yaw (the truck, 20 deg, ended
  // 21 deg off after a 5 mm y step).
  const Eigen::Quaterniond d = (goal * start.inverse()).normalized();
  const double theta = std::remainder(2.0 * std::atan2(d.z(), d.w()), 2.0 * M_PI);
  if (std::abs(theta) <= cfg_.palm_back_before_take) {
    if (nearest) *nearest = goal;
    return 0.0;
  }
  const Eigen::Quaterniond left =
      (Eigen::Quaterniond(Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitZ())) * goal).normalized();
  if (nearest) *nearest = left;
  return left.angularDistance(goal);
}

std::string ModelQExecutor::translate_reach_limits() const {
  if (object_.yaw_period > 0.0 || cfg_.can_regrasp || !cfg_.translate_palm_back) return translate_hold_limits();
  return fmt("a y or z step turns the palm back to zero before 3-4 take the %s when it is turned more than %.0f deg, "
             "and the %s's gait has no yaw regrasps: a goal with a translation must be within %.0f deg of the start's yaw",
             object_.name.c_str(), cfg_.palm_back_before_take * 180 / M_PI, object_.name.c_str(),
             cfg_.palm_back_before_take * 180 / M_PI);
}

bool ModelQExecutor::has_mode(Mode mode) const {
  if (mode == Mode::kRotX) return cfg_.can_roll;
  if (mode == Mode::kTransY || mode == Mode::kTransZ) return cfg_.can_translate;
  return mode == Mode::kRotZ;
}

std::string ModelQExecutor::reach_limits() const {
  if (cfg_.can_roll) return "";
  if (cfg_.can_regrasp) return "the " + object_.name + "'s gait has no rolls: it only yaws it";
  return fmt("the %s's gait has no rolls and no yaw regrasps: it only yaws it with the palm, within +-%.0f deg of the "
             "start", object_.name.c_str(), cfg_.palm_limit * 180 / M_PI);
}

double ModelQExecutor::yaw_residual() const {
  if (object_.yaw_period <= 0.0 || !have_pose()) return 0.0;
  return planar_residual(orientation().toRotationMatrix(), 0, 1, object_.yaw_period);  // about z: x-y plane
}

double ModelQExecutor::worst_tilt_about_pinch_axle(double* spread) const {
  const double mean = tilt_about_pinch_axle();
  const double newest = have_pose() ? tilt_about_pinch_axle(history_.latest().orientation) : mean;
  if (spread) *spread = std::abs(newest - mean);
  return std::abs(newest) > std::abs(mean) ? newest : mean;
}

double ModelQExecutor::tilt_about_pinch_axle() const {
  return have_pose() ? tilt_about_pinch_axle(orientation()) : 0.0;
}

double ModelQExecutor::tilt_about_pinch_axle(const Eigen::Quaterniond& q) const {
  if (object_.yaw_period <= 0.0) return 0.0;
  // In the palm's frame the pinch axle is x: the roll residual there.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-palm(), Eigen::Vector3d::UnitZ()).toRotationMatrix() * q.toRotationMatrix();
  return planar_residual(R, 1, 2, object_.yaw_period);
}

double ModelQExecutor::roll_residual() const {
  if (object_.yaw_period <= 0.0 || !have_pose()) return 0.0;
  return planar_residual(orientation().toRotationMatrix(), 1, 2, object_.yaw_period);  // about x: y-z plane
}

void ModelQExecutor::checkpoint() {
  if (!have_pose()) return;
  const Eigen::Quaterniond q = orientation();
  switch (job_) {
    case Job::kYaw: progress_ += twist_angle(q * checkpoint_q_.inverse(), Eigen::Vector3d::UnitZ()); break;
    case Job::kRoll: progress_ += twist_angle(q * checkpoint_q_.inverse(), Eigen::Vector3d::UnitX()); break;
    default: break;
  }
  if (trace_) {
    trace(fmt("checkpoint: yaw %.1f (was %.1f), roll %.1f (was %.1f) deg", twist_angle(q, Eigen::Vector3d::UnitZ()) * 180 / M_PI,
              twist_angle(checkpoint_q_, Eigen::Vector3d::UnitZ()) * 180 / M_PI, twist_angle(q, Eigen::Vector3d::UnitX()) * 180 / M_PI,
              twist_angle(checkpoint_q_, Eigen::Vector3d::UnitX()) * 180 / M_PI));
  }
  checkpoint_q_ = q;
}

Eigen::Vector2d ModelQExecutor::settle_target() const {
  // The pinch axle passes through the palm's rotation axis along the rotary pair's direction: the
  // centre of mass hangs under it when its horizontal offset across that direction is zero.
  const double x = have_pose() ? com().x() : 0.0;
  const double p = std::clamp(palm(), -cfg_.palm_limit - 0.1, cfg_.palm_limit + 0.1);
  return {x * std::tan(p), axle_z_ - cfg_.settle_drop - pinch_drag_[0]};
}

// ---------------------------------------------------------------------------------------------------
// Commands

void ModelQExecutor::set_pair(double goal, double current, double speed) {
  cmd_.goal_position[kPair] = goal;
  cmd_.current_limit[kPair] = current;
  cmd_.profile_velocity[kPair] = speed;
}

void ModelQExecutor::set_fingers(double g3, double g4, double current, double speed) {
  cmd_.goal_position[kF3] = g3;
  cmd_.goal_position[kF4] = g4;
  cmd_.current_limit[kF3] = current;
  cmd_.current_limit[kF4] = current;
  cmd_.profile_velocity[kF3] = speed;
  cmd_.profile_velocity[kF4] = speed;
}

void ModelQExecutor::set_palm(double goal) {
  cmd_.goal_position[kPalm] = std::clamp(goal, -cfg_.palm_limit, cfg_.palm_limit);
  cmd_.current_limit[kPalm] = 0.0;  // driver default (3 N m)
  cmd_.profile_velocity[kPalm] = cfg_.palm_speed;
}

// ---------------------------------------------------------------------------------------------------
// Primitive phases

void ModelQExecutor::plan_close_fingers(double squeeze, double speed) {
  if (speed <= 0.0) speed = cfg_.finger_approach_speed;
  plan_grasp_ = (plan_grasp_ == GraspState::kPair || plan_grasp_ == GraspState::kBoth) ? GraspState::kBoth
                                                                                       : GraspState::kFingers;
  Phase ph;
  ph.name = "3-4 close";
  ph.max_s = 2.5;
  ph.timeout_fails = true;
  ph.enter = [this, speed] {
    contact_[0] = contact_[1] = false;
    contact_time_ = -1;
    set_fingers(cfg_.finger_max + 0.1, cfg_.finger_max + 0.1, finger_current(), speed);
  };
  ph.tick = [this, squeeze] {
    const double elapsed = 1e-6 * static_cast<double>(now_ - phase_start_);
    for (int i = 0; i < 2; ++i) {
      const int m = kF3 + i;
      if (contact_[i]) continue;
      if (elapsed > 0.06 && motors_.current[m] > cfg_.finger_contact_current) {
        contact_[i] = true;
        contact_pos_[i] = motors_.position[m];
        cmd_.goal_position[m] = motors_.position[m] + squeeze;
        if (contact_[0] && contact_[1]) contact_time_ = now_;
      } else if (motors_.position[m] > cfg_.finger_max - 0.05) {
        fail(std::string("finger ") + (i == 0 ? "3" : "4") + " closed on nothing");
        return false;
      }
    }
    if (!(contact_[0] && contact_[1])) return false;
    if (1e-6 * static_cast<double>(now_ - contact_time_) < 0.15) return false;
    fingers_contact_mean_ = 0.5 * (contact_pos_[0] + contact_pos_[1]);
    grasp_ = (grasp_ == GraspState::kPair || grasp_ == GraspState::kBoth) ? GraspState::kBoth
                                                                           : GraspState::kFingers;
    settled_ = false;
    return true;
  };
  phases_.push_back(std::move(ph));
}

void ModelQExecutor::plan_open_pair(bool to_preapproach, Phase* before_open, bool take_checks) {
  // (Only with the palm at zero: 3-4's differential turns the object about the pinch axle, which lies
  // along hand x only then; the tilt is measured about hand x.)
  if (take_checks && plan_grasp_ == GraspState::kBoth && object_.yaw_period > 0.0) {
    // 3-4's moderate-friction pads, touching well above the centre of mass, cannot hold a cube tilted
    // about x: near 45 deg they wedge it down and out. While 1-2 still pinch (the axle is free in
    // torsion) 3-4 turn it square with their differential, by feedback on the measured tilt.
    plan_square_in_grip(cfg_.square_tol, cfg_.square_gain, true);
  }
  if (take_checks && plan_grasp_ == GraspState::kBoth && cfg_.take_max_depth > 0.0) {
    // 3-4 are about to hold the object alone: not if it hangs so far below the axle that their pads
    // meet it near its top edges (take_max_depth). The action fails with both pairs holding.
    Phase check;
    check.name = "take: depth below the axle";
    check.tick = [this] {
      if (!have_pose()) return true;
      const double depth = axle_z_ - com().z();
      if (depth > cfg_.take_max_depth) {
        fail(fmt("the object hangs %.1f mm below the pinch axle (pushed?): 3-4 cannot hold it alone there; stopped, "
                 "both pairs holding",
                 1e3 * depth));
      }
      return true;
    };
    phases_.push_back(std::move(check));
  }
  if (before_open != nullptr && plan_grasp_ == GraspState::kBoth) phases_.push_back(std::move(*before_open));
  plan_grasp_ = plan_grasp_ == GraspState::kBoth ? GraspState::kFingers : GraspState::kOpen;
  Phase ph;
  ph.name = "1-2 open";
  ph.max_s = 1.5;
  auto goal = std::make_shared<double>(cfg_.pair_open);
  auto partial = std::make_shared<bool>(false);
  ph.enter = [this, goal, partial, to_preapproach] {
    // Short of the last light pinch's stop, where the pre-approach waits: clear of the object if it has
    // turned only about the pinch axle (x) since (its extent along x is then unchanged; 3-4 move it in y
    // and z and turn it about x), and the placement starts sooner. Judged as 1-2 start to open (after
    // 3-4's take, which may have turned it).
    *partial = to_preapproach && cfg_.pair_open_to_preapproach && cfg_.pair_preapproach > 0.0 &&
               pair_light_contact_.has_value() && have_pose() &&
               swing_angle(orientation() * pair_light_q_.inverse(), Eigen::Vector3d::UnitX()) < 0.05;
    *goal = *partial ? std::max(cfg_.pair_open, *pair_light_contact_ - cfg_.pair_preapproach) : cfg_.pair_open;
    if (*partial && trace_) trace(fmt("1-2 open to the pre-approach (spool %.2f rad)", *goal));
    set_pair(*goal, cfg_.pair_current, cfg_.pair_speed);
  };
  ph.tick = [this, goal, partial] {
    // Fully open: at least pair_open_s, the time the fingers take to clear the object.
    const double elapsed = 1e-6 * static_cast<double>(now_ - phase_start_);
    const bool open = motors_.position[kPair] < *goal + 0.08 && (*partial || elapsed >= cfg_.pair_open_s);
    if (open) grasp_ = grasp_ == GraspState::kBoth ? GraspState::kFingers : GraspState::kOpen;
    return open;
  };
  phases_.push_back(std::move(ph));
}

void ModelQExecutor::plan_close_pair(double current, bool learn) {
  Phase ph;
  // A light pinch is the swing's (its stop and its lift are learned apart from the full pinch's).
  const bool light = current <= cfg_.pair_swing_current;
  ph.name = light ? "1-2 pinch light" : "1-2 pinch";
  ph.min_s = 0.25;
  ph.max_s = 1.5;
  const bool from_fingers = plan_grasp_ == GraspState::kFingers || pair_loose_planned_;
  pair_loose_planned_ = false;
  plan_grasp_ = plan_grasp_ == GraspState::kFingers ? GraspState::kBoth
                : plan_grasp_ == GraspState::kOpen  ? GraspState::kPair
                                                    : plan_grasp_;
  ph.enter = [this, current] {
    set_pair(cfg_.pair_close_goal, current, cfg_.pair_speed);
    pinch_z0_ = com().z();
  };
  ph.tick = [this, current, from_fingers, light, learn] {
    const bool still = std::abs(motors_.velocity[kPair]) < 0.05;
    const bool loaded = motors_.current[kPair] > 0.5 * current;
    const double elapsed = 1e-6 * static_cast<double>(now_ - phase_start_);
    if (still && loaded && elapsed >= 0.25) {
      if (light && learn) {
        pair_light_contact_ = motors_.position[kPair];
        if (have_pose()) pair_light_q_ = orientation();
      }
      if (learn && from_fingers && have_pose()) {
        // The pinch drags the object up as the distal links curl: learn by how much.
        const int k = light ? 1 : 0;
        const double lift = std::clamp(com().z() - pinch_z0_, -0.002, 0.008);
        pinch_drag_[k] += cfg_.pinch_drag_learn_rate * (lift - pinch_drag_[k]);
        if (trace_) trace(fmt("pinch lift %.2f mm -> drag[%d] %.2f mm", 1e3 * lift, k, 1e3 * pinch_drag_[k]));
      }
      grasp_ = grasp_ == GraspState::kFingers ? GraspState::kBoth
               : grasp_ == GraspState::kOpen  ? GraspState::kPair
                                              : grasp_;
      return true;
    }
    return false;
  };
  phases_.push_back(std::move(ph));
}

void ModelQExecutor::plan_loosen_pair(double current) {
  pair_loose_planned_ = true;
  Phase ph;
  ph.name = "1-2 loosen";
  ph.min_s = 0.15;
  ph.max_s = 0.15;
  ph.enter = [this, current] { set_pair(cfg_.pair_close_goal, current, cfg_.pair_speed); };
  ph.tick = [] { return true; };
  phases_.push_back(std::move(ph));
}

void ModelQExecutor::plan_square_in_grip(double tol, double gain, bool must_reach) {
  auto ok_since = std::make_shared<int64_t>(-1);
  Phase ph;
  ph.name = "3-4 square the tilt";
  ph.max_s = cfg_.square_timeout_s + 1.0;
  ph.enter = [this, ok_since] {
    *ok_since = -1;
    servo_s_ = 0.5 * (cmd_.goal_position[kF3] + cmd_.goal_position[kF4]);
    servo_d_ = 0.5 * (cmd_.goal_position[kF3] - cmd_.goal_position[kF4]);
  };
  ph.tick = [this, ok_since, tol, gain, must_reach] {
    if (std::abs(palm()) > kSquarePalmTol) return true;  // palm turned (yaw hand-over): not about hand x, skip
    if (!have_pose()) return false;
    const double e = -roll_residual();  // to the nearest square
    if (1e-6 * static_cast<double>(now_ - phase_start_) >= cfg_.square_timeout_s) {
      if (!must_reach || std::abs(e) < cfg_.square_accept) {
        if (trace_ && std::abs(e) >= tol) trace(fmt("%s: %.1f deg short at the timeout", phase_name_.c_str(), e * 180 / M_PI));
        return true;
      }
      // 1-2 must not let go of a cube 3-4 cannot hold. Once per action, 3-4 let go instead and the rest
      // of the plan is dropped: 1-2 hold the cube as they did before 3-4 took it, and the job plans on
      // from there by feedback (a push while 3-4 took the cube left it 12.6 deg tilted, beyond what 3-4
      // square, and the run stopped with both pairs holding). Else stop, holding with both pairs.
      if (square_retreats_ < cfg_.square_retreats) {
        ++square_retreats_;
        if (trace_) trace(fmt("%s: %.1f deg left at the timeout: 3-4 let go, 1-2 keep the cube", phase_name_.c_str(), e * 180 / M_PI));
        phases_.erase(phases_.begin() + 1, phases_.end());
        plan_grasp_ = GraspState::kBoth;
        pair_loose_planned_ = false;
        plan_release_fingers(cfg_.pair_current, cfg_.pair_current);
        plan_wait_rest("3-4 let go: rest", 0.1, 1.0);
        return true;
      }
      fail(fmt("3-4 could not square the cube's tilt (%.1f deg left)", e * 180 / M_PI));
      return false;
    }
    if (std::abs(e) < tol) {
      if (*ok_since < 0) *ok_since = now_;
      return 1e-6 * static_cast<double>(now_ - *ok_since) > 0.1;
    }
    *ok_since = -1;
    const double lim = cfg_.servo_rate * dt_;
    servo_d_ += std::clamp(gain * e * dt_, -lim, lim);
    servo_d_ = std::clamp(servo_d_, -cfg_.square_max_difference, cfg_.square_max_difference);
    set_fingers(servo_s_ + servo_d_, servo_s_ - servo_d_, finger_current(), cfg_.finger_open_speed);
    return false;
  };
  phases_.push_back(std::move(ph));
}

void ModelQExecutor::plan_open_fingers(double speed) {
  plan_grasp_ = plan_grasp_ == GraspState::kBoth ? GraspState::kPair : GraspState::kOpen;
  Phase ph;
  ph.name = speed < cfg_.finger_open_speed ? "3-4 release slowly" : "3-4 open";
  ph.max_s = 4.0;
  ph.enter = [this, speed] {
    set_fingers(cfg_.finger_open, cfg_.finger_open, finger_current(), speed);
  };
  ph.tick = [this] {
    const bool open = motors_.position[kF3] < cfg_.finger_open + 0.06 &&
                      motors_.position[kF4] < cfg_.finger_open + 0.06;
    if (open) grasp_ = grasp_ == GraspState::kBoth ? GraspState::kPair : GraspState::kOpen;
    return open;
  };
  phases_.push_back(std::move(ph));
}

void ModelQExecutor::plan_release_fingers(double pinch_current, double after_current, double speed) {
  if (speed <= 0.0) speed = cfg_.finger_release_speed;
  plan_grasp_ = plan_grasp_ == GraspState::kBoth ? GraspState::kPair : GraspState::kOpen;
  auto free_since = std::make_shared<int64_t>(-1);
  Phase ph;
  ph.name = "3-4 release";
  ph.max_s = 4.0;
  ph.enter = [this, free_since, pinch_current] {
    *free_since = -1;
    servo_s_ = 0.5 * (cmd_.goal_position[kF3] + cmd_.goal_position[kF4]);
    servo_d_ = 0.5 * (cmd_.goal_position[kF3] - cmd_.goal_position[kF4]);
    set_pair(cfg_.pair_close_goal, pinch_current, cfg_.pair_speed);
  };
  ph.tick = [this, free_since, after_current, speed] {
    const bool free = motors_.current[kF3] < cfg_.finger_free_current && motors_.current[kF4] < cfg_.finger_free_current;
    if (*free_since < 0) {
      servo_s_ -= speed * dt_;
      set_fingers(servo_s_ + servo_d_, servo_s_ - servo_d_, finger_current(), cfg_.finger_open_speed);
      if (free && servo_s_ < fingers_contact_mean_ - 0.02) {
        *free_since = now_;
        set_pair(cfg_.pair_close_goal, after_current, cfg_.pair_speed);
        set_fingers(cfg_.finger_open, cfg_.finger_open, finger_current(), cfg_.finger_open_speed);
      }
      return false;
    }
    const bool open = motors_.position[kF3] < cfg_.finger_open + 0.06 && motors_.position[kF4] < cfg_.finger_open + 0.06;
    if (open) grasp_ = grasp_ == GraspState::kBoth ? GraspState::kPair : GraspState::kOpen;
    return open;
  };
  phases_.push_back(std::move(ph));
}

void ModelQExecutor::plan_palm(std::function<double()> target, const std::string& name) {
  auto goal = std::make_shared<double>(0.0);
  Phase ph;
  ph.name = name;
  ph.max_s = 2.5;
  ph.enter = [this, target, goal] {
    *goal = std::clamp(target(), -cfg_.palm_limit, cfg_.palm_limit);
    set_palm(*goal);
  };
  ph.tick = [this, goal] {
    return std::abs(motors_.position[kPalm] - *goal) < cfg_.palm_tol && std::abs(motors_.velocity[kPalm]) < 0.08;
  };
  phases_.push_back(std::move(ph));
}

void ModelQExecutor::plan_servo(std::function<Eigen::Vector2d()> target, const std::string& name, double tol,
                                bool must_reach, bool long_timeout, double gain_y) {
  if (gain_y <= 0.0) gain_y = cfg_.servo_gain_y;
  Phase ph;
  ph.name = name;
  // Placing where 1-2 will pinch must succeed (a centre of mass pinched above the axle would flip):
  // it gets the time a slip-controlled lowering needs and fails, holding, if it cannot get close.
  ph.max_s = must_reach ? cfg_.servo_lower_timeout_s + 1.0 : long_timeout ? cfg_.servo_lower_timeout_s : cfg_.servo_timeout_s;
  ph.enter = [this] {
    servo_ok_since_ = -1;
    servo_floor_since_ = -1;
    servo_start_com_ = com();
    servo_s_ = 0.5 * (cmd_.goal_position[kF3] + cmd_.goal_position[kF4]);
    servo_d_ = 0.5 * (cmd_.goal_position[kF3] - cmd_.goal_position[kF4]);
  };
  ph.tick = [this, target, tol, must_reach, gain_y] {
    if (!have_pose()) return false;
    const Eigen::Vector2d t = target();
    if (must_reach && 1e-6 * static_cast<double>(now_ - phase_start_) >= cfg_.servo_lower_timeout_s) {
      if (servo_err_.norm() < cfg_.servo_accept) return true;
      fail(fmt("%s: could not place the object (%.1f mm off)", phase_name_.c_str(), 1e3 * servo_err_.norm()));
      return false;
    }
    const Eigen::Vector3d c = history_.mean_com(3);
    const double ey = t.x() - c.y();
    const double ez = t.y() - c.z();
    const double lim = cfg_.servo_rate * dt_;
    // Lowering below where 3-4 took the object means letting it slip down their pads (Coulomb
    // friction: once the grip passes the friction limit the slip runs away). s falls slowly while the
    // object is still, is held while it slides, and is bumped up to catch it when it slides fast.
    const double vz = history_.com_velocity(cfg_.slip_velocity_span_s * 1e6).z();
    // The grip is well above the slip limit while the finger currents are high: loosen fast there.
    const double grip = 0.5 * (motors_.current[kF3] + motors_.current[kF4]);
    const double down = grip > cfg_.slip_fast_current ? cfg_.servo_rate : cfg_.servo_down_rate;
    double ds = std::clamp(cfg_.servo_gain_z * ez * dt_, -down * dt_, lim);
    // At the grip floor a slip runs away faster than the camera (50 ms late, 0.2 s velocity window)
    // can see and catch it: lowering stops there, read from the servos' present current (5 ms).
    const bool at_floor = grip < cfg_.slip_floor_current;
    if (ez < 0.0) {
      if (vz < -cfg_.slip_catch_speed) {
        if (now_ - last_catch_ > static_cast<int64_t>(cfg_.slip_catch_interval_s * 1e6)) {
          ds = cfg_.slip_catch_step;
          last_catch_ = now_;
        } else {
          ds = 0.0;
        }
      } else if (vz < -cfg_.slip_speed) {
        ds = 0.0;
      }
      if (at_floor) ds = std::max(ds, 0.0);
    }
    servo_s_ += ds;
    servo_d_ += std::clamp(-gain_y * ey * dt_, -lim, lim);
    servo_s_ = std::max(servo_s_, fingers_contact_mean_ - cfg_.servo_min_below_contact);
    servo_s_ = std::min(servo_s_, cfg_.finger_max);
    servo_d_ = std::clamp(servo_d_, -0.35, 0.35);
    set_fingers(servo_s_ + servo_d_, servo_s_ - servo_d_, finger_current(), cfg_.finger_open_speed);
    // Convergence is judged on a longer mean than the control uses (the estimates are noisy).
    const Eigen::Vector3d cm = history_.mean_com(static_cast<std::size_t>(cfg_.servo_check_window));
    servo_err_ = Eigen::Vector2d(t.x() - cm.y(), t.y() - cm.z());
    if (servo_err_.norm() < tol) {
      if (servo_ok_since_ < 0) servo_ok_since_ = now_;
      return 1e-6 * static_cast<double>(now_ - servo_ok_since_) >= cfg_.servo_hold_s;
    }
    servo_ok_since_ = -1;
    // Lowering that the floor has held up for a while goes no lower in this grip (a catch after a slip
    // lifts the grip off the floor and restarts the wait). A placement that need not reach its target (a
    // translation, the swing's placement off the axle) ends there, short (a translation step reports
    // what it got); one that must succeed keeps trying until its timeout, then fails holding.
    if (at_floor && ez < 0.0) {
      // Still creeping down at the floor is progress: the wait restarts at each new low.
      if (servo_floor_since_ < 0 || cm.z() < servo_floor_low_ - cfg_.slip_floor_progress) {
        servo_floor_since_ = now_;
        servo_floor_low_ = cm.z();
      }
      if (!must_reach && 1e-6 * static_cast<double>(now_ - servo_floor_since_) >= cfg_.slip_floor_hold_s) {
        if (trace_) trace(fmt("%s: at the grip floor, %.1f mm short: lowering stops", phase_name_.c_str(), -1e3 * ez));
        ++floor_stops_;
        return true;
      }
    } else {
      servo_floor_since_ = -1;
    }
    return false;
  };
  phases_.push_back(std::move(ph));
}

bool ModelQExecutor::resting() const {
  // Judged on frames captured since the phase began (the estimates arrive with latency).
  return history_.count_since(phase_start_) >= static_cast<std::size_t>(cfg_.pose_window) &&
         history_.angular_speed(150000) < cfg_.rest_angular_speed &&
         history_.linear_speed(150000) < cfg_.rest_linear_speed;
}

void ModelQExecutor::plan_wait_rest(const std::string& name, double min_s, double max_s) {
  Phase ph;
  ph.name = name;
  ph.min_s = min_s;
  ph.max_s = max_s;
  ph.tick = [this] { return resting(); };
  phases_.push_back(std::move(ph));
}

// ---------------------------------------------------------------------------------------------------
// Composite steps

void ModelQExecutor::plan_palm_back_before_take(const std::string& what) {
  // Far off square to 3-4 (square to 1-2, with the palm turned), the object turns back with the palm
  // while 1-2 pinch it, before 3-4 take it (palm_back_before_take).
  if (plan_grasp_ != GraspState::kPair || std::abs(palm()) <= cfg_.palm_back_before_take) return;
  if (trace_) trace(fmt("%s: palm at %.1f deg: back to zero with 1-2 before 3-4 take", what.c_str(), palm() * 180 / M_PI));
  plan_palm([] { return 0.0; }, what + ": palm to zero, 1-2 pinching");
}

void ModelQExecutor::plan_settle() {
  plan_palm_back_before_take("settle");
  if (plan_grasp_ == GraspState::kPair || plan_grasp_ == GraspState::kOpen) plan_close_fingers(cfg_.finger_squeeze);
  if (plan_grasp_ == GraspState::kBoth) plan_open_pair();
  if (cfg_.settle_palm_to_residual && object_.yaw_period > 0.0) {
    plan_palm([this] { return yaw_residual(); }, "settle: palm to the yaw residual");
  }
  if (cfg_.place_before_pinch) {
    plan_servo([this] { return settle_target(); }, "settle: place under the axle", cfg_.servo_tol, true, false);
  }
  plan_close_pair(cfg_.pair_current);
  if (cfg_.settle_release_slow) {
    plan_release_fingers(cfg_.pair_current, cfg_.pair_current);
  } else {
    plan_open_fingers(cfg_.finger_open_speed);
  }
  plan_wait_rest("settle: rest", 0.1, 1.0);
  plan_mark_settled();
}

void ModelQExecutor::plan_mark_settled() {
  Phase mark;
  mark.name = "settled";
  mark.tick = [this] {
    settled_ = true;
    return true;
  };
  phases_.push_back(std::move(mark));
}

void ModelQExecutor::plan_yaw_regrasp() {
  // Hand-over to 3-4 at the palm limit; the object slips square on 3-4's pads; the palm comes back to
  // the object's measured yaw residual; 1-2 re-pinch squarely under the object's centre of mass.
  plan_close_fingers(cfg_.finger_regrasp_squeeze);
  if (object_.yaw_period > 0.0) {
    Phase taken;
    taken.name = "yaw: tilt in 3-4's take";
    taken.tick = [this] {
      const double t = worst_tilt_about_pinch_axle();
      if (std::abs(t) > cfg_.regrasp_max_tilt_taken) {
        resettle_or_fail(fmt("3-4's take left the cube tilted %.1f deg about the pinch axle (pushed?): 1-2 do not let go",
                             t * 180 / M_PI));
      }
      return true;
    };
    phases_.push_back(std::move(taken));
  }
  plan_open_pair();
  plan_wait_rest("yaw: slip to square", 0.15, 1.0);
  // The palm comes back to the object's yaw residual (1-2 pinch squarely); optionally to zero (1-2 then
  // pinch a few degrees off square, holding by friction; tried, it did not reduce the drift along x).
  plan_palm([this] { return cfg_.regrasp_palm_to_residual ? yaw_residual() : 0.0; }, "yaw: palm back");
  const double pinch = cfg_.regrasp_pair_current > 0.0 ? std::min(cfg_.regrasp_pair_current, cfg_.pair_current)
                                                       : cfg_.pair_current;
  if (cfg_.place_before_pinch) {
    plan_servo([this] { return settle_target(); }, "yaw: height servo", cfg_.servo_tol, true, false);
  }
  plan_close_pair(pinch, pinch >= cfg_.pair_current);
  if (cfg_.settle_release_slow) {
    // The lighter pinch only while the weight moves from 3-4 to 1-2 (the shift along the axle happens
    // then); the full pinch once 3-4 are off.
    plan_release_fingers(pinch, cfg_.pair_current);
  } else {
    plan_open_fingers(cfg_.finger_open_speed);
  }
  plan_wait_rest("yaw: rest", 0.1, 1.0);
  Phase mark;
  mark.name = "yaw: regrasped";
  mark.tick = [this] {
    settled_ = true;
    ++regrasps_;
    return true;
  };
  phases_.push_back(std::move(mark));
}

void ModelQExecutor::plan_roll_cycle(double cycle_target) {
  cycle_target_ = cycle_target;
  cycle_q0_ = orientation();
  plan_palm_back_before_take("roll");
  if (plan_grasp_ == GraspState::kPair || plan_grasp_ == GraspState::kOpen) plan_close_fingers(cfg_.finger_squeeze);
  Phase check;
  if (plan_grasp_ == GraspState::kBoth && cfg_.roll_done_by_take > 0.0) {
    check.name = "roll: done by the take?";
    check.tick = [this] {
      if (!have_pose()) return true;
      const double done = twist_angle(orientation() * cycle_q0_.inverse(), Eigen::Vector3d::UnitX());
      // The take turned it, the cycle's way, further than any landing leaves a cube off a square (only a
      // push does), and to within the tolerance of the cycle's target.
      const bool by_take = done * cycle_target_ > 0.0 && std::abs(done) > cfg_.landing_band &&
                           std::abs(cycle_target_ - done) < cfg_.roll_done_by_take;
      if (!by_take) return true;
      if (trace_) {
        trace(fmt("roll: the take turned the object %.1f deg of this cycle's %.1f: no swing, 1-2 pinch it afresh",
                  done * 180 / M_PI, cycle_target_ * 180 / M_PI));
      }
      // 1-2 let go and pinch again where 3-4 hold it: turned in their pinch, their compliant fingers
      // are wound up like a torsion spring, and letting 3-4 go at once sprang the cube 40 deg back.
      phases_.erase(phases_.begin() + 1, phases_.end());
      plan_grasp_ = GraspState::kBoth;
      pair_loose_planned_ = false;
      plan_open_pair(std::abs(palm()) <= cfg_.palm_tol, nullptr, false);
      plan_close_pair(cfg_.pair_current, false);
      plan_release_fingers(cfg_.pair_current, cfg_.pair_current);
      plan_wait_rest("roll: rest", 0.1, 0.6);
      Phase mark;
      mark.name = "roll: done by the take";
      mark.tick = [this] {
        settled_ = false;
        settle_before_yaw_ = true;  // pinched where 3-4 held it, not hanging as a swing leaves it
        return true;
      };
      phases_.push_back(std::move(mark));
      return true;
    };
  }
  // (Partly open only with the palm at zero: turning it, the pads would sweep round the object.) The
  // check comes once 3-4 have squared the cube, before 1-2 let go.
  if (plan_grasp_ == GraspState::kBoth) {
    plan_open_pair(std::abs(palm()) <= cfg_.palm_tol, check.tick ? &check : nullptr);
  }
  // The axle must lie along x: 3-4 hold while the palm turns back.
  if (std::abs(palm()) > cfg_.palm_tol) plan_palm([] { return 0.0; }, "roll: palm to zero");
  auto aim = [this] {
    const double done = twist_angle(orientation() * cycle_q0_.inverse(), Eigen::Vector3d::UnitX());
    double a = std::clamp(cycle_target_ - done, -1.9, 1.9);
    if (object_.yaw_period > 0.0 && std::abs(a) > 1e-3) {
      // Keep the landing within landing_band of a square: beyond it no grip squares the cube again.
      // A landing past the band in the step's direction goes on to the next square's band.
      const double p = object_.yaw_period;
      const double now_res = roll_residual();
      const double land = now_res + a;                          // relative to the current square
      const double k = std::round(land / p);                    // nearest square to the request
      double res = land - k * p;
      const double b = cfg_.landing_band;
      if (std::abs(res) > b) {
        // Candidates: the edge of square k's band on the landing's side, or the facing edge of the
        // neighbouring square's band; the nearer one, unless it makes no progress in the step's direction.
        const double sg = std::copysign(1.0, res), dir = std::copysign(1.0, a);
        const double c1 = k * p + sg * b, c2 = (k + sg) * p - sg * b;
        double c = std::abs(c1 - land) <= std::abs(c2 - land) ? c1 : c2;
        // Progress counts from where this cycle started (the take may have squared the cube already).
        const double start = now_res - done;
        if ((c - start) * dir < 0.25 * std::abs(cycle_target_)) c = (c == c1) ? c2 : c1;
        a = c - now_res;
      }
    }
    swing_aim_ = a;
    // The centre of mass goes to distance rho from the axle at angle a' (about +x) before straight
    // below it, then falls through a'. rho is what needs no lowering (3-4 can lift, not lower, the
    // object): the depth the object already hangs at, up to swing_radius. Swings land a little short
    // of their aim (friction on the axle, 3-4's release), by a ratio learned from each swing.
    const double depth = std::max(0.002, axle_light_z_ - (servo_start_com_.z() + pinch_drag_[1]));
    const double aa = std::clamp(a / swing_gain_, -2.0, 2.0);
    const double c = std::cos(aa);
    const double radius = (cfg_.swing_radius_small > 0.0 && std::abs(aa) < cfg_.swing_small_below)
                              ? cfg_.swing_radius_small
                              : cfg_.swing_radius;
    const double rho = (c > 0.05 && !cfg_.swing_lower) ? std::clamp(depth / c, cfg_.swing_radius_min, radius) : radius;
    swing_asked_ = aa;
    swing_rho_ = rho;
    return Eigen::Vector2d(-rho * std::sin(aa), axle_light_z_ - rho * std::cos(aa) - pinch_drag_[1]);
  };
  if (cfg_.pair_preapproach > 0.0 && pair_light_contact_) {
    // 1-2 come to just short of where their last light pinch stopped while 3-4 place the object: the
    // light pinch after the placement then has only that gap to close.
    Phase pre;
    pre.name = "roll: 1-2 approach";
    pre.enter = [this] {
      set_pair(*pair_light_contact_ - cfg_.pair_preapproach, cfg_.pair_swing_current, cfg_.pair_speed);
    };
    pre.tick = [] { return true; };
    phases_.push_back(std::move(pre));
  }
  plan_servo(aim, "roll: place off the axle", cfg_.servo_tol, false, false, cfg_.roll_servo_gain_y);
  plan_close_pair(cfg_.pair_swing_current);
  Phase mark;
  mark.name = "roll: swing start";
  mark.tick = [this] {
    swing_com0_ = com();
    swing_q0_ = orientation();
    return true;
  };
  phases_.push_back(std::move(mark));
  plan_release_fingers(cfg_.pair_release_current, cfg_.pair_swing_current, cfg_.swing_release_speed);
  {
    // The swing ends when the object rests with its centre of mass under the axle (or at the
    // timeout). Seen once in 20 randomised runs: the object rested 7 mm off the axle 0.5 s into the
    // swing; ending there, the full re-pinch caught it mid-swing, it landed 30 deg off a square and
    // the next take could not square it.
    auto reported = std::make_shared<bool>(false);
    Phase ph;
    ph.name = "roll: swing";
    ph.min_s = 0.3;
    ph.max_s = cfg_.swing_timeout_s;
    ph.enter = [reported] { *reported = false; };
    ph.tick = [this, reported] {
      if (cfg_.swing_slide_catch > 0.0 && have_pose() && axle_light_z_ - com().z() > swing_rho_ + cfg_.swing_slide_catch) {
        // Lower than the swing can take it: it slides down the light pinch (pushed): the full pinch now.
        if (trace_) trace(fmt("swing: %.1f mm below the light axle: sliding down the pinch, caught", 1e3 * (axle_light_z_ - com().z())));
        return true;
      }
      if (!resting()) return false;
      if (std::abs(com().y()) < cfg_.swing_rest_offset) return true;
      if (trace_ && !*reported) trace(fmt("swing at rest %.1f mm off the axle: waiting", 1e3 * com().y()));
      *reported = true;
      return false;
    };
    phases_.push_back(std::move(ph));
  }
  Phase swung;
  swung.name = "roll: swung";
  swung.tick = [this] {
    ++swings_;
    settled_ = false;
    settle_before_yaw_ = false;
    repinch_z0_ = com().z();
    // The swing is a rotation about the pinch axle: its fixed point in the y-z plane is the axle.
    const double d = twist_angle(orientation() * swing_q0_.inverse(), Eigen::Vector3d::UnitX());
    if (!cfg_.swing_gain_from_landing) learn_swing_gain(d, "got");
    if (std::abs(d) > 0.35) {
      Eigen::Matrix2d R;
      R << std::cos(d), -std::sin(d), std::sin(d), std::cos(d);
      const Eigen::Vector3d c1 = com();
      const Eigen::Vector2d p0(swing_com0_.y(), swing_com0_.z()), p1(c1.y(), c1.z());
      const Eigen::Vector2d c = (Eigen::Matrix2d::Identity() - R).inverse() * (p1 - R * p0);
      if (c.allFinite() && std::abs(c.x()) < 0.006) {
        const double est = std::clamp(c.y(), cfg_.axle_z_light - cfg_.axle_learn_bound,
                                      cfg_.axle_z_light + cfg_.axle_learn_bound);
        axle_light_z_ += cfg_.axle_learn_rate * (est - axle_light_z_);
        if (trace_) {
          trace(fmt("swing %.1f deg, light axle at y %.2f z %.2f mm -> %.2f", d * 180 / M_PI, 1e3 * c.x(),
                    1e3 * c.y(), 1e3 * axle_light_z_));
        }
      }
    }
    return true;
  };
  phases_.push_back(std::move(swung));
  plan_close_pair(cfg_.pair_current);
  plan_wait_rest("roll: re-pinch", 0.1, 0.6);
  Phase lift;
  lift.name = "roll: re-pinched";
  lift.tick = [this] {
    // A full pinch raises the pads (and the hanging object) by as much as the full axle sits above the
    // light one.
    const double l = std::clamp(com().z() - repinch_z0_, 0.0, 0.008);
    const double est = std::clamp(axle_light_z_ + l, cfg_.axle_z - cfg_.axle_learn_bound, cfg_.axle_z + cfg_.axle_learn_bound);
    axle_z_ += cfg_.axle_learn_rate * (est - axle_z_);
    if (trace_) trace(fmt("re-pinch lift %.2f mm -> full axle %.2f mm", 1e3 * l, 1e3 * axle_z_));
    // Where it landed, in the full pinch, is what the next swing's aim is judged by.
    if (cfg_.swing_gain_from_landing) {
      learn_swing_gain(twist_angle(orientation() * swing_q0_.inverse(), Eigen::Vector3d::UnitX()), "landed");
    }
    return true;
  };
  phases_.push_back(std::move(lift));
}

void ModelQExecutor::learn_swing_gain(double turned, const char* what) {
  // Only swings asked more than 10 deg teach the ratio.
  if (std::abs(swing_asked_) <= 0.17) return;
  const double ratio = std::clamp(turned / swing_asked_, 0.6, 1.3);
  swing_gain_ += cfg_.swing_gain_learn_rate * (ratio - swing_gain_);
  swing_gain_ = std::clamp(swing_gain_, 0.7, 1.2);
  if (trace_) {
    trace(fmt("swing asked %.1f deg (aim %.1f, rho %.1f mm), %s %.1f: gain -> %.2f", swing_asked_ * 180 / M_PI,
              swing_aim_ * 180 / M_PI, swing_rho_ * 1e3, what, turned * 180 / M_PI, swing_gain_));
  }
}

bool ModelQExecutor::plan_next_finger_roll() {
  // Roll by 3-4's differential with 1-2 pinching (their pads are nearly free in torsion): one stroke
  // per cycle, 3-4 open and close again between strokes. For objects whose centre of mass lies on the
  // pinch axle whatever their roll (a sphere), where a gravity swing has nothing to swing.
  const double before = progress_;
  checkpoint();
  if (cycles_ > 0) {
    stalls_ = std::abs(progress_ - before) < cfg_.finger_roll_stall ? stalls_ + 1 : 0;
    if (stalls_ >= 2) {
      if (trace_) trace(fmt("roll: two strokes without progress, stopping at %.1f deg", progress_ * 180 / M_PI));
      return false;
    }
  }
  const double rem = action_.magnitude - progress_;
  if (cycles_ >= max_cycles_) return false;
  if (cycles_ > 0 && std::abs(rem) < cfg_.finger_roll_tol) return false;
  bool recentre = false;
  double keep_z = 0.0;
  if (have_pose()) {
    // Each stroke walks the object a little sideways along the pads, against the push: past
    // finger_roll_recentre 3-4 take it and put it back under the axle (keeping its height), 1-2 pinch
    // again. Past the bounds below (a recentring that did not work) it is stopped safely, 1-2 pinching.
    const Eigen::Vector3d c = com();
    if (c.z() > axle_z_ + cfg_.finger_roll_max_rise || std::abs(c.y()) > cfg_.finger_roll_max_shift) {
      if (cycles_ > 0 && std::abs(rem) < cfg_.finger_roll_done_band) {
        // The roll is done but for a correction stroke it has no room for: the action ends, the object
        // where it is (a -90 deg roll of the sphere landed -91.8 deg, 16.4 mm up, and was failed here).
        if (trace_) trace(fmt("finger roll: %.1f deg from the goal, no room for another stroke (%.1f mm above the axle): done",
                              rem * 180 / M_PI, 1e3 * (c.z() - axle_z_)));
        return false;
      }
      if (cfg_.finger_roll_end_short && cycles_ > 0) {
        if (trace_) trace(fmt("finger roll: y %.1f mm, %.1f mm above the axle after %.1f of %.1f deg: ends short", 1e3 * c.y(),
                              1e3 * (c.z() - axle_z_), progress_ * 180 / M_PI, action_.magnitude * 180 / M_PI));
        return false;
      }
      fail(fmt("finger roll: the object has crept along the pads (y %.1f mm, %.1f mm above the axle); stopped, "
               "1-2 pinching", 1e3 * c.y(), 1e3 * (c.z() - axle_z_)));
      return false;
    }
    recentre = std::abs(c.y()) > cfg_.finger_roll_recentre;
    keep_z = c.z();
  }
  if (trace_) trace(fmt("finger roll stroke %d/%d: progress %.1f deg, rest %.1f deg", cycles_ + 1, max_cycles_, progress_ * 180 / M_PI, rem * 180 / M_PI));
  ++cycles_;
  if (std::abs(palm()) > cfg_.palm_tol) {
    // The pinch axle must lie along x: 3-4 hold while the palm turns back, 1-2 pinch again.
    if (plan_grasp_ == GraspState::kPair || plan_grasp_ == GraspState::kOpen) plan_close_fingers(cfg_.finger_squeeze);
    if (plan_grasp_ == GraspState::kBoth) plan_open_pair();
    plan_palm([] { return 0.0; }, "roll: palm to zero");
  }
  if (recentre && plan_grasp_ != GraspState::kFingers) {
    if (plan_grasp_ == GraspState::kPair) plan_close_fingers(cfg_.finger_roll_squeeze);
    plan_open_pair();
  }
  if (recentre) {
    plan_servo([keep_z] { return Eigen::Vector2d(0.0, keep_z); }, "roll: recentre", cfg_.servo_tol, false, false);
  }
  if (plan_grasp_ == GraspState::kFingers) plan_close_pair(cfg_.pair_current);
  if (plan_grasp_ == GraspState::kPair) plan_close_fingers(cfg_.finger_roll_squeeze);
  const double goal = rem;
  auto q0 = std::make_shared<Eigen::Quaterniond>(Eigen::Quaterniond::Identity());
  auto ok_since = std::make_shared<int64_t>(-1);
  auto end_since = std::make_shared<int64_t>(-1);
  Phase ph;
  ph.name = "roll: 3-4 stroke";
  ph.max_s = cfg_.finger_roll_stroke_s;
  ph.enter = [this, q0, ok_since, end_since] {
    *q0 = orientation();
    *ok_since = -1;
    *end_since = -1;
    set_pair(cfg_.pair_close_goal, cfg_.finger_roll_pair_current, cfg_.pair_speed);
    servo_s_ = 0.5 * (cmd_.goal_position[kF3] + cmd_.goal_position[kF4]);
    servo_d_ = 0.5 * (cmd_.goal_position[kF3] - cmd_.goal_position[kF4]);
  };
  ph.tick = [this, goal, q0, ok_since, end_since] {
    if (!have_pose()) return false;
    const double done = twist_angle(orientation() * q0->inverse(), Eigen::Vector3d::UnitX());
    const double e = goal - done;
    if (std::abs(e) < cfg_.finger_roll_tol) {
      if (*ok_since < 0) *ok_since = now_;
      if (1e-6 * static_cast<double>(now_ - *ok_since) > 0.1) return true;
    } else {
      *ok_since = -1;
    }
    const double rate = std::clamp(cfg_.finger_roll_gain * e, -cfg_.finger_roll_rate, cfg_.finger_roll_rate);
    servo_d_ = std::clamp(servo_d_ + rate * dt_, -cfg_.finger_roll_max_difference, cfg_.finger_roll_max_difference);

    set_fingers(servo_s_ + servo_d_, servo_s_ - servo_d_, finger_current(), cfg_.finger_open_speed);
    if (std::abs(servo_d_) >= cfg_.finger_roll_max_difference - 1e-9) {
      // End of the stroke: let the fingers get there, then start the next one.
      if (*end_since < 0) *end_since = now_;
      return 1e-6 * static_cast<double>(now_ - *end_since) > 0.2;
    }
    return false;
  };
  phases_.push_back(std::move(ph));
  // Let go with the difference kept (opening the more curled finger first would drag the object back).
  plan_release_fingers(cfg_.finger_roll_hold_current, cfg_.finger_roll_hold_current, cfg_.finger_roll_release_speed);
  Phase mark;
  mark.name = "roll: pinched";
  mark.tick = [this] {
    settled_ = true;  // nothing hangs off the axle: the state yaw runs from
    return true;
  };
  phases_.push_back(std::move(mark));
  plan_wait_rest("roll: rest", 0.1, 1.0);
  return true;
}

double ModelQExecutor::sag_floor() const {
  return std::isfinite(grasp_com_z_) ? grasp_com_z_ + cfg_.z_sag_floor : -std::numeric_limits<double>::infinity();
}

bool ModelQExecutor::plan_next_sag() {
  // z down by 1-2 loosening (z_sag_current): one cycle per call, the object in 1-2's pinch throughout.
  const double target = std::max(start_com_.z() + action_.magnitude, sag_floor());
  if (!have_pose()) return false;
  const double z = com().z();
  if (stage_ > 0 && trace_) trace(fmt("z sag %d: %.1f mm above the target", stage_, 1e3 * (z - target)));
  if (z - target < cfg_.z_sag_tol) return false;
  if (stage_ > 1 && sag_last_z_ - z < 0.0003) return false;  // no progress: the step ends short
  if (stage_ >= cfg_.z_sag_cycles) return false;
  sag_last_z_ = z;
  ++stage_;
  auto p0 = std::make_shared<double>(0.0);
  Phase sag;
  sag.name = "z: 1-2 loosened";
  sag.max_s = cfg_.z_sag_s;
  sag.enter = [this, p0] { *p0 = motors_.position[kPair]; };
  sag.tick = [this, p0, target] {
    if (!have_pose()) return true;
    if (com().z() - target < cfg_.z_sag_tol || motors_.position[kPair] - *p0 < -cfg_.z_sag_open) return true;
    set_pair(cfg_.pair_close_goal, cfg_.z_sag_current, cfg_.pair_speed);
    return false;
  };
  phases_.push_back(std::move(sag));
  Phase back;
  back.name = "z: 1-2 pinch again";
  back.min_s = 0.15;
  back.max_s = 0.3;
  back.enter = [this] { set_pair(cfg_.pair_close_goal, cfg_.z_sag_hold_current, cfg_.pair_speed); };
  back.tick = [] { return true; };
  phases_.push_back(std::move(back));
  plan_wait_rest("z: rest", 0.1, 1.0);
  Phase mark;
  mark.name = "z: lowered";
  mark.tick = [this] {
    settled_ = true;  // it hangs in 1-2's pinch, as a finger roll leaves it
    return true;
  };
  phases_.push_back(std::move(mark));
  return true;
}

bool ModelQExecutor::plan_square_in_hold() {
  // A translated cube, in 3-4's hold off the pinch axle in y (a swing would hang it back under the axle,
  // undoing the translation), asked for a roll to a square: 1-2 pinch lightly where it is, 3-4 square it
  // by their difference, and both pairs keep it. Letting 1-2 go again lets 3-4's hold tilt it back (the
  // tilt and y lie on one curve there); a full pinch lifts it 5 mm (0.25 A: 0.6 mm, and 1.5 mm lost in y;
  // controller/modes/README.md).
  if (cfg_.translated_square_current <= 0.0 || object_.yaw_period <= 0.0 || grasp_ != GraspState::kFingers ||
      !have_pose() || std::abs(palm()) > kSquarePalmTol || std::abs(com().y()) < cfg_.translated_hold_y ||
      std::abs(action_.magnitude) > cfg_.translated_square_max) {
    return false;
  }
  const double p = object_.yaw_period;
  double target = roll_residual() + action_.magnitude;
  target -= p * std::round(target / p);
  if (std::abs(target) > cfg_.roll_correct_band) return false;
  if (trace_) {
    trace(fmt("roll in 3-4's hold %.1f mm off the axle in y: 1-2 pinch lightly, 3-4 square it (%.1f deg), both keep it",
              1e3 * com().y(), -roll_residual() * 180 / M_PI));
  }
  plan_close_pair(cfg_.translated_square_current, false);
  plan_square_in_grip(cfg_.roll_correct_square_tol, cfg_.roll_correct_square_gain, false);
  plan_wait_rest("roll: squared in the hold", 0.1, 1.0);
  return true;
}

bool ModelQExecutor::plan_roll_correction(double rem) {
  if (!cfg_.roll_correct || object_.yaw_period <= 0.0 || !have_pose() || std::abs(rem) < cfg_.roll_correct_tol) {
    return false;
  }
  // Where the roll should have ended, relative to the nearest square of the present pose.
  const double p = object_.yaw_period;
  const double now_res = roll_residual();
  double target = now_res + rem;
  target -= p * std::round(target / p);
  if (std::abs(target) > cfg_.roll_correct_band) return false;
  if (trace_) {
    trace(fmt("roll: landed %.1f deg off the target (%.1f deg from a square): squared %s", rem * 180 / M_PI,
              target * 180 / M_PI, cfg_.roll_correct_in_pinch ? "in the pinch" : "by a settle"));
  }
  if (!cfg_.roll_correct_in_pinch) {
    plan_settle();
    return true;
  }
  // 3-4 close on the hanging cube and turn it square by their difference while 1-2 keep their full
  // pinch, then let go with the difference kept: about 1.5 s, where a settle (1-2 open, place under
  // the axle, re-pinch) takes 3.5-4.5 s. Only squaring holds this way: a turn away from a square
  // (tried, to 15 deg) springs back as 3-4 let go (1-2's pads stick and their compliant fingers wind up;
  // with 1-2 loosened for the turn the centre of mass walks sideways instead: controller/modes/README.md).
  plan_close_fingers(cfg_.finger_squeeze, cfg_.roll_correct_approach_speed);
  plan_square_in_grip(cfg_.roll_correct_square_tol, cfg_.roll_correct_square_gain, false);
  plan_release_fingers(cfg_.pair_current, cfg_.pair_current);
  plan_wait_rest("roll: squared", 0.1, 1.0);
  return true;
}

// ---------------------------------------------------------------------------------------------------
// Job planning

bool ModelQExecutor::yaw_from_hang_ok() const {
  if (grasp_ != GraspState::kPair || !cfg_.yaw_from_hanging || !cfg_.place_before_pinch || !have_pose()) return false;
  // From the hang a roll leaves, a yaw needs no settle if the palm alone does it, or if the object hangs
  // near the settled height and its yaw residual leaves the slip to square at the palm limit clear of 45 deg.
  const bool stroke_only = std::abs(palm() + action_.magnitude - progress_) <= cfg_.palm_limit;
  const double below = axle_z_ - cfg_.settle_drop - com().z();  // under the settled height
  // The residual that matters is the object's yaw off square to 1-2 (the palm), not to the hand: a palm
  // stroke from the hang (a yaw that needed none of this check) turns both together. Taken against the
  // hand, a cube a roll left 7 deg off square to 1-2 and a 7 deg stroke then squared to the hand passed
  // as square; the next yaw's slip to square at the palm limit started at 46 deg and dropped it
  // (scripts/fig9b.sh --seed 10).
  const double p = object_.yaw_period;
  double residual = yaw_residual() - palm();
  if (p > 0.0) residual -= p * std::round(residual / p);
  // 3-4 take it at the palm limit, where they cannot square a tilt about the pinch axle.
  const double tilt = tilt_about_pinch_axle();
  const bool ok = stroke_only ||
                  (below < cfg_.yaw_hang_depth && residual * std::copysign(1.0, action_.magnitude) > -cfg_.yaw_hang_tol &&
                   std::abs(tilt) <= cfg_.yaw_hang_max_tilt);
  if (trace_) {
    trace(fmt("yaw from the hang: residual %.1f deg, tilt %.1f deg, %.1f mm below the settled height", residual * 180 / M_PI,
              tilt * 180 / M_PI, 1e3 * below) +
          (stroke_only ? ", palm stroke only" : "") + (ok ? " -> no settle" : " -> settle first"));
  }
  return ok;
}

bool ModelQExecutor::plan_next() {
  plan_grasp_ = grasp_;
  pair_loose_planned_ = false;
  switch (job_) {
    case Job::kNone:
      return false;
    case Job::kGrasp:
      if (stage_ == 0) {
        stage_ = 1;
        // 3-4 first: a first pinch by 1-2 of an object off their axle would swing it before any
        // feedback runs. The object hangs in 3-4 while its support goes away; the settle step then
        // puts it under the pinch axle and hands it to 1-2.
        if (cfg_.grasp_pair_first) {
          plan_close_pair(cfg_.pair_current);
        } else {
          plan_close_fingers(cfg_.finger_squeeze);
        }
        Phase wait;
        wait.name = "grasp: wait for the support to go";
        wait.min_s = 1.8;
        wait.max_s = 1.8;
        phases_.push_back(std::move(wait));
        return true;
      }
      if (stage_ == 1) {
        stage_ = 2;
        if (cfg_.grasp_pair_first) {
          // Placed with the centre of mass under the axle: it hangs settled.
          plan_wait_rest("grasp: rest", 0.2, 1.5);
          plan_mark_settled();
        } else {
          plan_settle();
        }
        return true;
      }
      if (have_pose()) grasp_com_z_ = com().z();
      return false;
    case Job::kSettle:
      if (stage_ == 0) {
        stage_ = 1;
        plan_settle();
        return true;
      }
      return false;
    case Job::kHandover:
      if (stage_ == 0) {
        stage_ = 1;
        if (plan_grasp_ == GraspState::kPair || plan_grasp_ == GraspState::kOpen) {
          plan_close_fingers(cfg_.finger_regrasp_squeeze);
        }
        if (plan_grasp_ == GraspState::kBoth) plan_open_pair();
        plan_wait_rest("hand-over: rest", 0.15, 1.0);
        return true;
      }
      return false;
    case Job::kYaw: {
      if (stage_ == 99) return false;
      const bool resettle = yaw_resettle_;
      yaw_resettle_ = false;
      if (resettle || grasp_ != GraspState::kPair || (!settled_ && (settle_before_yaw_ || !yaw_from_hang_ok()))) {
        // A resettle (resettle_or_fail): 3-4 let go again if they had taken it, 1-2 turn the cube back
        // with the palm, and the settle's take squares it.
        if (resettle && grasp_ == GraspState::kBoth) plan_open_fingers(cfg_.finger_open_speed);
        settle_before_yaw_ = false;
        plan_settle();
        return true;
      }
      double rem;
      if (stage_ == 0) {
        rem = action_.magnitude;  // palm strokes are rigid: open loop until a regrasp
      } else {
        checkpoint();
        rem = action_.magnitude - progress_;
        if (std::abs(rem) < cfg_.yaw_tol) return false;
      }
      if (stage_ > 2 + static_cast<int>(std::abs(action_.magnitude) / (M_PI / 2.0)) * 2) {
        return false;  // regrasp budget spent: report what was reached
      }
      const double p = palm();
      if (trace_) trace(fmt("yaw stage %d: progress %.1f deg, rest %.1f deg, palm %.1f deg", stage_, progress_ * 180 / M_PI, rem * 180 / M_PI, p * 180 / M_PI));
      if (std::abs(p + rem) <= cfg_.palm_limit) {
        stage_ = 99;
        plan_palm([p, rem] { return p + rem; }, "yaw: palm stroke");
        return true;
      }
      const double lim = std::copysign(cfg_.palm_limit, rem);
      plan_palm([lim] { return lim; }, "yaw: palm to the limit");
      if (object_.yaw_period > 0.0) {
        // 3-4 cannot take a cube tilted far about the pinch axle (wedged out, as in a roll): a roll torque
        // during the stroke can swing it there on 1-2's nearly torsion-free axle (regrasp_max_tilt).
        // Judged on the newest frame and the window's mean, once the cube is not swinging (the mean lags
        // a swing: 1.5 times seed 2 passed at the stroke's end on the mean and was taken at 52 deg).
        Phase check;
        check.name = "yaw: tilt before the take";
        check.max_s = 1.5;
        check.tick = [this] {
          double spread = 0.0;
          const double t = worst_tilt_about_pinch_axle(&spread);
          const bool swinging = spread > cfg_.regrasp_swing_tol;
          if (swinging && 1e-6 * static_cast<double>(now_ - phase_start_) < 1.0) return false;
          if (std::abs(t) > cfg_.regrasp_max_tilt) {
            resettle_or_fail(fmt("the cube is tilted %.1f deg about the pinch axle (pushed?): 3-4 cannot take it for the regrasp",
                                 t * 180 / M_PI));
          }
          return true;
        };
        phases_.push_back(std::move(check));
      }
      {
        Phase centred;
        centred.name = "yaw: centred for the take";
        centred.tick = [this] {
          if (!have_pose()) return true;
          const Eigen::Vector3d c = com();
          const double r = std::hypot(c.x(), c.y());
          if (r > cfg_.take_max_offset) {
            resettle_or_fail(fmt("the object is %.1f mm off the palm axis (x %.1f, y %.1f mm): 3-4 would take it off centre "
                                 "for the regrasp",
                                 1e3 * r, 1e3 * c.x(), 1e3 * c.y()));
          }
          return true;
        };
        phases_.push_back(std::move(centred));
      }
      plan_yaw_regrasp();
      stage_ = stage_ + 1;
      return true;
    }
    case Job::kRoll: {
      if (stage_ == kSquaredInHold) return false;
      if (stage_ == 0 && plan_square_in_hold()) {
        stage_ = kSquaredInHold;
        return true;
      }
      if (cfg_.roll_by_fingers) return plan_next_finger_roll();
      checkpoint();
      const double rem = action_.magnitude - progress_;
      if (cycles_ >= max_cycles_ || (cycles_ > 0 && std::abs(rem) < 0.035)) {
        if (stage_ == 0 && cycles_ > 0 && plan_roll_correction(rem)) {
          stage_ = 1;
          return true;
        }
        return false;
      }
      const double target = rem / static_cast<double>(max_cycles_ - cycles_);
      if (trace_) trace(fmt("roll cycle %d/%d: progress %.1f deg, swing target %.1f deg", cycles_ + 1, max_cycles_, progress_ * 180 / M_PI, target * 180 / M_PI));
      ++cycles_;
      plan_roll_cycle(target);
      return true;
    }
    case Job::kTransY:
    case Job::kTransZ: {
      const bool y = job_ == Job::kTransY;
      if (!y && action_.magnitude < 0.0 && cfg_.z_sag_current > 0.0) {
        // Held by 1-2 (as a roll or a yaw leaves it), through their loosened pinch down to the sag floor;
        // held by 3-4 (a translation's hold), or from that floor, by 3-4's slip-controlled lowering below.
        if (stage_ == 0) {
          z_by_sag_ = plan_grasp_ == GraspState::kPair && have_pose() && com().z() - sag_floor() > cfg_.z_sag_tol;
        }
        if (z_by_sag_) return plan_next_sag();
      }
      double z_floor = axle_z_ - cfg_.settle_drop - cfg_.z_min_below_settle;
      if (cfg_.z_min_below_grasp > 0.0 && std::isfinite(grasp_com_z_)) {
        z_floor = std::max(z_floor, grasp_com_z_ - cfg_.z_min_below_grasp);
      }
      const Eigen::Vector2d t(start_com_.y() + (y ? action_.magnitude : 0.0),
                              std::max(std::min(start_com_.z(), z_floor), start_com_.z() + (y ? 0.0 : action_.magnitude)));
      if (stage_ == 0 && trace_ && !y && t.y() > start_com_.z() + action_.magnitude + 1e-4) {
        trace(fmt("z: the target is clamped %.1f mm below the settled height (z_min_below_settle)",
                  1e3 * cfg_.z_min_below_settle));
      }
      if (stage_ > 0) {
        // A lowering that stopped at the grip floor regrips (1-2 pinch, 3-4 let go and take afresh, 1-2
        // open) and goes on: from a fresh take it slips further (z 10 mm down from 5.5-5.7 on 3 of 4
        // seeds where one hold stopped short).
        const bool short_at_floor = !y && floor_stops_ > floor_stops_at_start_ + (stage_ - 1) && have_pose() &&
                                    com().z() - t.y() > 2.0 * cfg_.servo_tol;
        if (!short_at_floor || stage_ > cfg_.z_floor_regrips) return false;
        ++stage_;
        if (trace_) trace(fmt("z: %.1f mm short at the grip floor: regrip %d", 1e3 * (com().z() - t.y()), stage_ - 1));
        plan_close_pair(cfg_.pair_current, false);
        plan_release_fingers(cfg_.pair_current, cfg_.pair_current);
      } else {
        stage_ = 1;
      }
      if (cfg_.translate_palm_back) plan_palm_back_before_take(y ? "y" : "z");
      if (plan_grasp_ == GraspState::kPair || plan_grasp_ == GraspState::kOpen) plan_close_fingers(cfg_.finger_squeeze);
      if (plan_grasp_ == GraspState::kBoth) plan_open_pair();
      plan_servo([t] { return t; }, y ? "y: move" : "z: move", cfg_.servo_tol, false, true);
      // The object stays in 3-4's hold: a 1-2 re-pinch would drag it up again (and the next rotation
      // starts with its own settle or placement anyway).
      Phase mark;
      mark.name = "translated";
      mark.tick = [this] {
        settled_ = false;
        return true;
      };
      phases_.push_back(std::move(mark));
      return true;
    }
  }
  return false;
}

}  // namespace fg::modes
