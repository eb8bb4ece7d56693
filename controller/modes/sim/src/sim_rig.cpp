#include "fg/modes/sim_rig.hpp"

#include "fg/modes/model_q_modes.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <mujoco/mujoco.h>

namespace fg::modes {

namespace {

Eigen::Quaterniond small_rotation(const Eigen::Vector3d& v) {
  const double a = v.norm();
  if (a < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, v / a));
}

}  // namespace

Eigen::Quaterniond to_eigen(const fg::sim::Quat& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

Eigen::Vector3d relative_twists(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q0) {
  const Eigen::Quaterniond d = q * q0.inverse();
  return {twist_angle(d, Eigen::Vector3d::UnitX()), twist_angle(d, Eigen::Vector3d::UnitY()),
          twist_angle(d, Eigen::Vector3d::UnitZ())};
}

SimRig::SimRig(const RigConfig& config) : config_(config), rng_(config.seed) {
  fg::sim::SimConfig sc;
  sc.object = config.object;
  sc.scene_file = config.scene_file;
  sc.models_dir = config.models_dir;
  sim_ = std::make_unique<fg::sim::HandSim>(sc);
  apply_variation();
  reset(canonical_start());
}

void SimRig::apply_variation() {
  // The variations are model parameters (what a different build of the hand or a different object
  // would have), set once before the first step.
  sim_->modify_model([this](mjModel* m) {
    const Variation& v = config_.variation;
    const int body = mj_name2id(m, mjOBJ_BODY, "object");
    if (body >= 0) {
      m->body_mass[body] *= v.mass_scale;
      for (int i = 0; i < 3; ++i) m->body_inertia[3 * body + i] *= v.mass_scale;
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_bodyid[g] == body) m->geom_friction[3 * g] *= v.object_friction_scale;
      }
    }
    static const char* kPads[4] = {"f1_pad", "f2_pad", "f3_pad", "f4_pad"};
    for (int i = 0; i < 4; ++i) {
      const int g = mj_name2id(m, mjOBJ_GEOM, kPads[i]);
      if (g >= 0) m->geom_friction[3 * g] *= v.pad_friction_scale[i];
    }
    // Explicit contact pairs (a scene's object-specific pad contacts) carry their own friction: the pad
    // variations apply to them too.
    for (int p = 0; p < m->npair; ++p) {
      for (int i = 0; i < 4; ++i) {
        const int g = mj_name2id(m, mjOBJ_GEOM, kPads[i]);
        if (g < 0 || (m->pair_geom1[p] != g && m->pair_geom2[p] != g)) continue;
        // (As with the pads' own friction, which has priority over the object's: the pad's scale.)
        m->pair_friction[5 * p] *= v.pad_friction_scale[i];
        m->pair_friction[5 * p + 1] *= v.pad_friction_scale[i];
      }
    }
    static const char* kTendons[3] = {"t_rotary", "t_f3", "t_f4"};
    for (const char* t : kTendons) {
      const int id = mj_name2id(m, mjOBJ_TENDON, t);
      if (id >= 0) m->tendon_frictionloss[id] = v.tendon_frictionloss;
    }
  });
}

ObjectModel SimRig::object_model() const {
  ObjectModel om;
  om.name = config_.object;
  const mjModel* m = sim_->model();
  const int body = mj_name2id(m, mjOBJ_BODY, "object");
  if (body >= 0) {
    // body_ipos/iquat: the centre of mass in the body frame, from the object's mass properties
    // (what the CAD model gives; not run-time truth).
    om.com_in_object = Eigen::Vector3d(m->body_ipos[3 * body], m->body_ipos[3 * body + 1], m->body_ipos[3 * body + 2]);
  }
  om.yaw_period = config_.object == "cube" ? M_PI / 2.0 : 0.0;
  return om;
}

GaitConfig SimRig::gait_config() const { return config_.gait ? *config_.gait : gait_for(config_.object); }

fg::sim::Pose SimRig::canonical_start() const {
  const ObjectModel om = object_model();
  if (config_.object != "cube") {
    const mjModel* m = sim_->model();
    const int body = mj_name2id(m, mjOBJ_BODY, "object");
    const int adr = m->jnt_qposadr[m->body_jntadr[body]];
    fg::sim::Pose p;
    p.position = {m->qpos0[adr], m->qpos0[adr + 1], m->qpos0[adr + 2]};
    p.orientation = {m->qpos0[adr + 3], m->qpos0[adr + 4], m->qpos0[adr + 5], m->qpos0[adr + 6]};
    return p;
  }
  fg::sim::Pose p;
  // Centre of mass a little below the rotary pair's pinch height: closing 3-4 lifts the object a few mm.
  p.position = {-om.com_in_object.x(), -om.com_in_object.y(), -0.135 - om.com_in_object.z()};
  p.orientation = {1.0, 0.0, 0.0, 0.0};
  return p;
}

int64_t SimRig::utime() const { return static_cast<int64_t>(std::llround(sim_->time() * 1e6)); }

std::string SimRig::pose_source() const {
  std::ostringstream os;
  if (config_.noise_enabled) {
    os << "simulator truth via PoseEstimate + noise (" << config_.noise.position_sigma * 1e3 << " mm, "
       << config_.noise.rotation_sigma * 180.0 / M_PI << " deg sigma per axis, "
       << config_.noise.min_latency_frames << "-" << config_.noise.max_latency_frames << " frames latency)";
  } else {
    os << "simulator truth via PoseEstimate, no noise, " << config_.noise.min_latency_frames << "-"
       << config_.noise.max_latency_frames << " frames latency";
  }
  return os.str();
}

void SimRig::reset(const fg::sim::Pose& start) {
  sim_->reset();
  sim_->place_object(start);
  filter_ = fg::sim::CommandFilter();
  seq_ = 0;
  in_flight_.clear();
  next_status_ = sim_->time();
  next_tick_ = sim_->time();
  sample_status();
  // The tracker has been following the object on its support: an estimate is there from the start.
  capture_pose();
  delivered_ = in_flight_.back().second;
  in_flight_.clear();
}

void SimRig::sample_status() {
  const auto r = sim_->read_servos();
  status_.utime = utime();
  for (int i = 0; i < kNumMotors; ++i) {
    status_.position[i] = r[i].position;
    status_.velocity[i] = r[i].velocity;
    status_.current[i] = r[i].current;
    status_.hardware_error[i] = 0;
  }
  status_.driver_ok = !sim_->diverged();
}

void SimRig::capture_pose() {
  const fg::sim::ObjectState s = sim_->object_state();
  PoseEstimate e;
  e.capture_utime = utime();
  e.position = Eigen::Vector3d(s.pose.position[0], s.pose.position[1], s.pose.position[2]);
  e.orientation = to_eigen(s.pose.orientation);
  if (config_.noise_enabled) {
    std::normal_distribution<double> np(0.0, config_.noise.position_sigma);
    std::normal_distribution<double> nr(0.0, config_.noise.rotation_sigma);
    e.position += Eigen::Vector3d(np(rng_), np(rng_), np(rng_));
    e.orientation = (small_rotation(Eigen::Vector3d(nr(rng_), nr(rng_), nr(rng_))) * e.orientation).normalized();
  }
  e.quality = 0.9;
  e.valid = true;
  std::uniform_int_distribution<int> lat(config_.noise.min_latency_frames,
                                         std::max(config_.noise.min_latency_frames, config_.noise.max_latency_frames));
  in_flight_.emplace_back(lat(rng_), e);
}

void SimRig::physics_until(double t) {
  while (sim_->time() < t - 1e-9) {
    sim_->step(1);
    if (sim_->time() >= next_status_ - 1e-9) {
      sample_status();
      next_status_ += 1.0 / config_.status_hz;
    }
  }
}

void SimRig::send(const MotorCommand& c) {
  fg::sim::RawHandCommand raw;
  raw.utime = utime();
  raw.seq = ++seq_;
  for (int i = 0; i < kNumMotors; ++i) {
    raw.goal_position[i] = c.goal_position[i];
    raw.torque_enable[i] = c.torque_enable[i];
    raw.current_limit[i] = c.current_limit[i];
    raw.profile_velocity[i] = c.profile_velocity[i];
  }
  fg::sim::HandGoals goals;
  if (filter_.apply(raw, &goals) != fg::sim::CommandFilter::Verdict::kRejected) sim_->set_goals(goals);
}

StepResult SimRig::run(ModelQExecutor& ex, double timeout_s, const std::function<void(const TickInfo&)>& observer) {
  const double t_end = sim_->time() + timeout_s;
  StepResult last;
  last.status = Status::kRunning;
  bool first = true;
  while (first || (ex.busy() && sim_->time() < t_end)) {
    first = false;
    next_tick_ += 1.0 / config_.control_hz;
    physics_until(next_tick_);
    // Deliver the estimates whose latency has passed, then capture this frame.
    for (auto& f : in_flight_) --f.first;
    for (auto it = in_flight_.begin(); it != in_flight_.end();) {
      if (it->first <= 0) {
        if (it->second.capture_utime > delivered_.capture_utime) delivered_ = it->second;
        it = in_flight_.erase(it);
      } else {
        ++it;
      }
    }
    capture_pose();
    last = ex.step(utime(), delivered_, status_);
    send(last.command);
    if (observer) {
      TickInfo info;
      info.time = sim_->time();
      info.truth = sim_->object_state();
      info.estimate = delivered_;
      info.motors = status_;
      info.result = last;
      observer(info);
    }
    if (last.status == Status::kFailed) break;
  }
  return last;
}

StepResult SimRig::grasp(ModelQExecutor& ex, double timeout_s, const std::function<void(const TickInfo&)>& observer) {
  ex.begin_grasp(utime(), delivered_, status_);
  sim_->schedule_pedestal_retraction(config_.pedestal_delay_s);
  return run(ex, timeout_s, observer);
}

StepResult SimRig::act(ModelQExecutor& ex, const Action& a, double timeout_s,
                       const std::function<void(const TickInfo&)>& observer) {
  ex.begin_action(a, utime(), delivered_, status_);
  return run(ex, timeout_s, observer);
}

void SimRig::idle(ModelQExecutor& ex, double seconds, const std::function<void(const TickInfo&)>& observer) {
  const double t_end = sim_->time() + seconds;
  while (sim_->time() < t_end - 1e-9) run(ex, 0.0, observer);
}

}  // namespace fg::modes
