#include "fg/sim/hand_sim.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <mujoco/mujoco.h>

#include "fg/sim/mujoco_handlers.hpp"

namespace fg::sim {

namespace fs = std::filesystem;

const std::vector<std::string>& object_names() {
  static const std::vector<std::string> names{"cube", "sphere", "truck", "duck", "bunny"};
  return names;
}

bool is_object_name(const std::string& name) {
  const auto& n = object_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}

std::string default_models_dir() {
  if (const char* env = std::getenv("FG_MODELS_DIR"); env != nullptr && env[0] != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path candidate = exe.parent_path().parent_path() / "models";
    if (fs::exists(candidate / "model_q.xml", ec)) return candidate.string();
  }
#ifdef FG_SIM_MODELS_DIR
  return FG_SIM_MODELS_DIR;
#else
  return "models";
#endif
}

namespace {

int require_id(const mjModel* m, mjtObj type, const char* name, const std::string& scene) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw SimError(scene + ": the scene has no '" + name + "' (" + mju_type2Str(type) + ")");
  return id;
}

}  // namespace

HandSim::HandSim(const SimConfig& config) : config_(config), object_(config.object) {
  install_headless_mujoco_handlers();
  if (!config.scene_file.empty()) {
    scene_path_ = config.scene_file;
  } else {
    if (!is_object_name(object_)) throw SimError("unknown object '" + object_ + "'");
    const std::string dir = config.models_dir.empty() ? default_models_dir() : config.models_dir;
    scene_path_ = (fs::path(dir) / ("scene_" + object_ + ".xml")).string();
  }
  std::error_code ec;
  if (!fs::exists(scene_path_, ec)) {
    throw SimError("scene file not found: " + scene_path_ +
                   " (build the assets: cmake --build <build> --target fg_assets)");
  }
  for (auto& s : servos_) s = Xm430Servo(config.servo);
  char error[1024] = "";
  const int64_t warnings_before = mujoco_warning_count();
  m_ = mj_loadXML(scene_path_.c_str(), nullptr, error, sizeof(error));
  if (m_ == nullptr) throw SimError("cannot load " + scene_path_ + ": " + error);
  if (error[0] != '\0') load_warning_ = error;
  if (mujoco_warning_count() != warnings_before) {
    load_warning_ += (load_warning_.empty() ? "" : "; ") + std::string("MuJoCo warned while compiling");
  }
  d_ = mj_makeData(m_);
  if (d_ == nullptr) {
    mj_deleteModel(m_);
    throw SimError("cannot allocate MuJoCo data for " + scene_path_);
  }
  try {
    resolve_ids();
  } catch (...) {
    mj_deleteData(d_);
    mj_deleteModel(m_);
    throw;
  }
  reset();
}

HandSim::~HandSim() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void HandSim::resolve_ids() {
  static const char* kActuators[kNumMotors] = {"m_rotary", "m_f3", "m_f4", "m_palm"};
  for (int i = 0; i < kNumMotors; ++i) {
    const int a = require_id(m_, mjOBJ_ACTUATOR, kActuators[i], scene_path_);
    actuator_[i] = a;
    if (m_->actuator_trntype[a] == mjTRN_TENDON) {
      spool_[i] = true;
    } else if (m_->actuator_trntype[a] == mjTRN_JOINT) {
      spool_[i] = false;
      const int j = m_->actuator_trnid[2 * a];
      palm_qpos_[i] = m_->jnt_qposadr[j];
      palm_dof_[i] = m_->jnt_dofadr[j];
    } else {
      throw SimError(scene_path_ + ": actuator " + kActuators[i] + " must act on a tendon or a joint");
    }
  }
  object_body_ = require_id(m_, mjOBJ_BODY, "object", scene_path_);
  const int jnt = m_->body_jntadr[object_body_];
  if (jnt < 0 || m_->jnt_type[jnt] != mjJNT_FREE) throw SimError(scene_path_ + ": 'object' needs a free joint");
  object_qpos_ = m_->jnt_qposadr[jnt];
  static const char* kPads[4] = {"f1_pad", "f2_pad", "f3_pad", "f4_pad"};
  for (int i = 0; i < 4; ++i) pad_geom_[i] = require_id(m_, mjOBJ_GEOM, kPads[i], scene_path_);
  const int ped = mj_name2id(m_, mjOBJ_BODY, "pedestal");
  pedestal_mocap_ = ped >= 0 ? m_->body_mocapid[ped] : -1;
}

void HandSim::modify_model(const std::function<void(mjModel*)>& edit) {
  if (!edit) throw SimError("modify_model: no edit given");
  if (steps_ != 0) throw SimError("modify_model: the model can only be edited before the first step");
  edit(m_);
}

void HandSim::reset() {
  mj_resetData(m_, d_);
  mj_forward(m_, d_);
  steps_ = 0;
  dropped_ = false;
  diverged_ = false;
  retract_at_ = -1.0;
  perturbation_end_ = -1.0;
  perturbation_ = Perturbation{};
  for (int i = 0; i < kNumMotors; ++i) {
    const double angle = spool_[i] ? d_->actuator_length[actuator_[i]] : d_->qpos[palm_qpos_[i]];
    servos_[i].reset(angle);
  }
  CommandFilter defaults;
  goals_ = defaults.initial_goals();
  for (int i = 0; i < kNumMotors; ++i) servos_[i].set_goal(goals_[i]);
  for (int i = 0; i < 3; ++i) object_home_[i] = d_->xpos[3 * object_body_ + i];
  if (pedestal_mocap_ >= 0) {
    for (int i = 0; i < 3; ++i) pedestal_home_[i] = d_->mocap_pos[3 * pedestal_mocap_ + i];
  }
  warning_seen_ = {};
  for (int w = 0; w < 8 && w < mjNWARNING; ++w) warning_seen_[w] = d_->warning[w].number;
  warnings_base_ = 0;
}

void HandSim::place_object(const Pose& pose) {
  if (steps_ != 0) throw SimError("place_object: the object can only be placed before the first step (reset first)");
  for (int i = 0; i < 3; ++i) d_->qpos[object_qpos_ + i] = pose.position[i];
  mjtNum q[4] = {pose.orientation[0], pose.orientation[1], pose.orientation[2], pose.orientation[3]};
  mju_normalize4(q);
  for (int i = 0; i < 4; ++i) d_->qpos[object_qpos_ + 3 + i] = q[i];
  for (int i = 0; i < 6; ++i) d_->qvel[m_->jnt_dofadr[m_->body_jntadr[object_body_]] + i] = 0.0;
  mj_forward(m_, d_);
  for (int i = 0; i < 3; ++i) object_home_[i] = d_->xpos[3 * object_body_ + i];
  if (pedestal_mocap_ >= 0) {
    pedestal_home_ = {object_home_[0], object_home_[1], object_lowest_z()};
    for (int i = 0; i < 3; ++i) d_->mocap_pos[3 * pedestal_mocap_ + i] = pedestal_home_[i];
    mj_forward(m_, d_);
  }
}

void HandSim::set_goals(const HandGoals& goals) {
  goals_ = goals;
  for (int i = 0; i < kNumMotors; ++i) servos_[i].set_goal(goals[i]);
}

void HandSim::schedule_pedestal_retraction(double delay_s) {
  if (retract_at_ >= 0.0) return;
  retract_at_ = d_->time + std::max(0.0, delay_s);
  retract_start_z_ = pedestal_home_[2];
}

bool HandSim::pedestal_clear() const {
  if (pedestal_mocap_ < 0) return true;
  if (retract_at_ < 0.0) return false;
  return d_->time >= retract_at_ + config_.pedestal_retract_distance / config_.pedestal_retract_speed;
}

void HandSim::update_pedestal() {
  if (pedestal_mocap_ < 0 || retract_at_ < 0.0 || d_->time < retract_at_) return;
  const double lowered =
      std::min(config_.pedestal_retract_distance, (d_->time - retract_at_) * config_.pedestal_retract_speed);
  d_->mocap_pos[3 * pedestal_mocap_ + 2] = retract_start_z_ - lowered;
}

bool HandSim::perturb(const Perturbation& p, std::string* why) {
  auto fail = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p.force[i]) || !std::isfinite(p.torque[i])) return fail("non-finite force or torque");
  }
  if (!std::isfinite(p.duration) || p.duration <= 0.0 || p.duration > 2.0) return fail("duration not in (0, 2] s");
  const double f = std::sqrt(p.force[0] * p.force[0] + p.force[1] * p.force[1] + p.force[2] * p.force[2]);
  const double t = std::sqrt(p.torque[0] * p.torque[0] + p.torque[1] * p.torque[1] + p.torque[2] * p.torque[2]);
  if (f > 20.0) return fail("|force| > 20 N");
  if (t > 1.0) return fail("|torque| > 1 N m");
  perturbation_ = p;
  perturbation_end_ = d_->time + p.duration;
  return true;
}

bool HandSim::perturbation_active() const { return perturbation_end_ > d_->time; }

void HandSim::step(int n) {
  const double dt = m_->opt.timestep;
  for (int k = 0; k < n; ++k) {
    update_pedestal();
    mjtNum* xfrc = d_->xfrc_applied + 6 * object_body_;
    if (perturbation_end_ > d_->time) {
      for (int i = 0; i < 3; ++i) {
        xfrc[i] = perturbation_.force[i];
        xfrc[3 + i] = perturbation_.torque[i];
      }
    } else {
      for (int i = 0; i < 6; ++i) xfrc[i] = 0.0;
    }
    const double t_before = d_->time;
    mj_step1(m_, d_);
    for (int i = 0; i < kNumMotors; ++i) {
      const int a = actuator_[i];
      if (spool_[i]) {
        d_->ctrl[a] = servos_[i].step_spool(dt, d_->actuator_length[a], d_->actuator_velocity[a]);
      } else {
        d_->ctrl[a] = servos_[i].direct_torque(dt, d_->qpos[palm_qpos_[i]], d_->qvel[palm_dof_[i]]);
      }
    }
    mj_step2(m_, d_);
    ++steps_;
    if (check_divergence()) {
      // MuJoCo reset mjData (time included); keep the clock running so time never goes backwards.
      d_->time = t_before + dt;
    }
    if (!dropped_) {
      const mjtNum* p = d_->xpos + 3 * object_body_;
      const double dx = p[0] - object_home_[0], dy = p[1] - object_home_[1], dz = p[2] - object_home_[2];
      if (std::sqrt(dx * dx + dy * dy + dz * dz) > config_.drop_distance) dropped_ = true;
    }
  }
}

void HandSim::step_for(double seconds) {
  const int n = static_cast<int>(std::ceil(seconds / m_->opt.timestep - 1e-9));
  step(std::max(0, n));
}

void HandSim::advance_to(double t) {
  const double dt = m_->opt.timestep;
  while (d_->time + dt <= t + 1e-9) step(1);
  const double rest = t - d_->time;
  if (rest > 1e-7) {
    m_->opt.timestep = rest;
    step(1);
    m_->opt.timestep = dt;
  }
}

bool HandSim::check_divergence() {
  // MuJoCo resets mjData itself when accelerations blow up (and bumps these counters); the simulation
  // is then no longer the one that was running, so the driver latches the fault.
  static const int kBad[3] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};
  bool now = false;
  for (int w : kBad) {
    if (d_->warning[w].number != warning_seen_[w]) {
      warning_seen_[w] = d_->warning[w].number;
      now = true;
    }
  }
  if (now) {
    if (!diverged_) ++divergences_;
    diverged_ = true;
  }
  return now;
}

int64_t HandSim::sim_warnings() const {
  int64_t n = 0;
  for (int w = 0; w < mjNWARNING; ++w) n += d_->warning[w].number;
  return n;
}

std::array<ServoReading, kNumMotors> HandSim::read_servos() const {
  std::array<ServoReading, kNumMotors> r{};
  for (int i = 0; i < kNumMotors; ++i) r[i] = servos_[i].read();
  return r;
}

ObjectState HandSim::object_state() const {
  ObjectState s;
  for (int i = 0; i < 3; ++i) s.pose.position[i] = d_->xpos[3 * object_body_ + i];
  for (int i = 0; i < 4; ++i) s.pose.orientation[i] = d_->xquat[4 * object_body_ + i];
  mjtNum vel[6];
  mj_objectVelocity(m_, d_, mjOBJ_BODY, object_body_, vel, 0);
  for (int i = 0; i < 3; ++i) {
    s.angular_velocity[i] = vel[i];
    s.linear_velocity[i] = vel[3 + i];
  }
  s.dropped = dropped_;
  return s;
}

std::vector<GeomState> HandSim::hand_geoms() const {
  std::vector<GeomState> out;
  for (int g = 0; g < m_->ngeom; ++g) {
    const int b = m_->geom_bodyid[g];
    if (b == 0 || b == object_body_) continue;
    GeomState s;
    s.type = m_->geom_type[g];
    for (int i = 0; i < 3; ++i) {
      s.size[i] = m_->geom_size[3 * g + i];
      s.pose.position[i] = d_->geom_xpos[3 * g + i];
    }
    mjtNum q[4];
    mju_mat2Quat(q, d_->geom_xmat + 9 * g);
    for (int i = 0; i < 4; ++i) s.pose.orientation[i] = q[i];
    const char* bname = mj_id2name(m_, mjOBJ_BODY, b);
    const std::string body = bname ? bname : "";
    if (body.size() >= 2 && body[0] == 'f' && std::isdigit(static_cast<unsigned char>(body[1]))) {
      s.group = GeomGroup::kFinger;
    } else if (body.rfind("palm", 0) == 0) {
      s.group = GeomGroup::kPalm;
    } else {
      s.group = GeomGroup::kOther;
    }
    const char* gname = mj_id2name(m_, mjOBJ_GEOM, g);
    s.name = gname ? gname : "";
    out.push_back(s);
  }
  return out;
}

Vec3 HandSim::pad_in_object(int finger) const {
  const int g = pad_geom_.at(finger - 1);
  const mjtNum* x = d_->xpos + 3 * object_body_;
  const mjtNum* R = d_->xmat + 9 * object_body_;
  mjtNum rel[3] = {d_->geom_xpos[3 * g] - x[0], d_->geom_xpos[3 * g + 1] - x[1], d_->geom_xpos[3 * g + 2] - x[2]};
  mjtNum local[3];
  mju_mulMatTVec(local, R, rel, 3, 3);
  return {local[0], local[1], local[2]};
}

int HandSim::object_hand_contacts() const {
  int n = 0;
  for (int c = 0; c < d_->ncon; ++c) {
    const int b1 = m_->geom_bodyid[d_->contact[c].geom1];
    const int b2 = m_->geom_bodyid[d_->contact[c].geom2];
    const int other = b1 == object_body_ ? b2 : (b2 == object_body_ ? b1 : -1);
    if (other <= 0) continue;
    const char* name = mj_id2name(m_, mjOBJ_BODY, other);
    if (name && std::string(name) != "pedestal") ++n;
  }
  return n;
}

double HandSim::pad_slip_speed(int finger, bool* in_contact) const {
  const int pad = pad_geom_.at(finger - 1);
  double worst = 0.0;
  bool touching = false;
  auto point_velocity = [&](int body, const mjtNum* point, mjtNum out[3]) {
    mjtNum vel[6];
    mj_objectVelocity(m_, d_, mjOBJ_BODY, body, vel, 0);  // [angular, linear at the body origin], world
    const mjtNum r[3] = {point[0] - d_->xpos[3 * body], point[1] - d_->xpos[3 * body + 1],
                         point[2] - d_->xpos[3 * body + 2]};
    mjtNum wxr[3];
    mju_cross(wxr, vel, r);
    for (int i = 0; i < 3; ++i) out[i] = vel[3 + i] + wxr[i];
  };
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    const bool mine = (con.geom1 == pad && m_->geom_bodyid[con.geom2] == object_body_) ||
                      (con.geom2 == pad && m_->geom_bodyid[con.geom1] == object_body_);
    if (!mine) continue;
    touching = true;
    mjtNum va[3], vb[3];
    point_velocity(m_->geom_bodyid[pad], con.pos, va);
    point_velocity(object_body_, con.pos, vb);
    mjtNum rel[3] = {va[0] - vb[0], va[1] - vb[1], va[2] - vb[2]};
    const mjtNum* n = con.frame;  // first row: contact normal
    const mjtNum vn = mju_dot3(rel, n);
    for (int i = 0; i < 3; ++i) rel[i] -= vn * n[i];
    worst = std::max(worst, static_cast<double>(mju_norm3(rel)));
  }
  if (in_contact) *in_contact = touching;
  return worst;
}

bool HandSim::pad_contact_point(int finger, Vec3* point) const {
  const int pad = pad_geom_.at(finger - 1);
  Vec3 sum{};
  int n = 0;
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    const bool mine = (con.geom1 == pad && m_->geom_bodyid[con.geom2] == object_body_) ||
                      (con.geom2 == pad && m_->geom_bodyid[con.geom1] == object_body_);
    if (!mine) continue;
    for (int i = 0; i < 3; ++i) sum[i] += con.pos[i];
    ++n;
  }
  if (n == 0) return false;
  if (point) {
    for (int i = 0; i < 3; ++i) (*point)[i] = sum[i] / n;
  }
  return true;
}

double HandSim::object_lowest_z() const {
  double lowest = 1e9;
  for (int g = 0; g < m_->ngeom; ++g) {
    if (m_->geom_bodyid[g] != object_body_) continue;
    if (m_->geom_contype[g] == 0 && m_->geom_conaffinity[g] == 0) continue;  // visual only
    const mjtNum* p = d_->geom_xpos + 3 * g;
    const mjtNum* R = d_->geom_xmat + 9 * g;
    const mjtNum* s = m_->geom_size + 3 * g;
    switch (m_->geom_type[g]) {
      case mjGEOM_SPHERE: lowest = std::min(lowest, p[2] - s[0]); break;
      case mjGEOM_BOX:
        for (int c = 0; c < 8; ++c) {
          const double lx = (c & 1 ? 1 : -1) * s[0], ly = (c & 2 ? 1 : -1) * s[1], lz = (c & 4 ? 1 : -1) * s[2];
          lowest = std::min(lowest, p[2] + R[6] * lx + R[7] * ly + R[8] * lz);
        }
        break;
      case mjGEOM_MESH: {
        const int mesh = m_->geom_dataid[g];
        const int adr = m_->mesh_vertadr[mesh];
        for (int v = 0; v < m_->mesh_vertnum[mesh]; ++v) {
          const float* lv = m_->mesh_vert + 3 * (adr + v);
          lowest = std::min(lowest, p[2] + R[6] * lv[0] + R[7] * lv[1] + R[8] * lv[2]);
        }
        break;
      }
      default:
        lowest = std::min(lowest, p[2] - m_->geom_rbound[g]);
        break;
    }
  }
  return lowest;
}

double HandSim::time() const { return d_->time; }
double HandSim::timestep() const { return m_->opt.timestep; }

}  // namespace fg::sim
