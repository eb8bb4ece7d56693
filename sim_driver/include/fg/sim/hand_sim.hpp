// The simulated Model Q: one MuJoCo scene (models/scene_<object>.xml), four XM430 servo models writing
// the actuator controls every physics step, a retractable pedestal the object starts on (a person's
// hand, in the lab), perturbation forces on the object, and what the simulator knows that a real rig
// would not (object truth, every geom pose) for the tracker's renderer and for scoring.
//
// The object moves only through contact: after place_object() (initial placement, right after reset)
// nothing here writes its pose. Pure library: no transport, no wall clock.
#pragma once

#include <array>
#include <functional>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fg/sim/motor_command.hpp"
#include "fg/sim/servo.hpp"

struct mjModel_;
struct mjData_;

namespace fg::sim {

class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // w x y z

struct Pose {
  Vec3 position{};
  Quat orientation{1.0, 0.0, 0.0, 0.0};
};

struct SimConfig {
  std::string object = "cube";   // one of object_names()
  std::string models_dir;        // directory holding scene_<object>.xml and assets/; empty = default
  std::string scene_file;        // explicit scene file; overrides object + models_dir when set
  ServoParams servo;
  double pedestal_retract_speed = 0.10;     // m/s
  double pedestal_retract_distance = 0.12;  // m
  double drop_distance = 0.06;   // m: the object counts as dropped this far from its start position
};

// Simulator truth about the object.
struct ObjectState {
  Pose pose;             // body frame in the hand frame
  Vec3 linear_velocity{};   // m/s, hand frame
  Vec3 angular_velocity{};  // rad/s, hand frame
  bool dropped = false;     // latched until reset
};

enum class GeomGroup : int8_t { kPalm = 0, kFinger = 1, kOther = 2 };

struct GeomState {
  int type = 0;        // mjtGeom
  Vec3 size{};         // MuJoCo size parameters, m
  Pose pose;           // geom frame in the hand frame
  GeomGroup group = GeomGroup::kOther;
  std::string name;
};

struct Perturbation {
  Vec3 force{};    // N, hand frame, at the object's centre of mass
  Vec3 torque{};   // N m, hand frame
  double duration = 0.0;  // s
};

// The objects that have scenes.
const std::vector<std::string>& object_names();
bool is_object_name(const std::string& name);

// Default models directory: $FG_MODELS_DIR if set, else the build tree's models/ next to bin/ of the
// running executable, else the build directory this library was configured in.
std::string default_models_dir();

class HandSim {
 public:
  // Loads the scene; throws SimError with MuJoCo's message on a missing file, a parse error or a scene
  // without the names the driver needs. Any load warning is kept in load_warning().
  explicit HandSim(const SimConfig& config);
  ~HandSim();
  HandSim(const HandSim&) = delete;
  HandSim& operator=(const HandSim&) = delete;

  // Back to the scene's initial state: hand open, object on the pedestal, servos at zero, latches clear.
  void reset();
  // Initial placement of the object, before the first step after construction or reset(); the pedestal
  // moves under it. Throws SimError once stepping began: after that the object moves only by contact.
  void place_object(const Pose& pose);

  void set_goals(const HandGoals& goals);
  const HandGoals& goals() const { return goals_; }

  // Advances n physics steps.
  void step(int n = 1);
  // Advances by at least `seconds` of simulated time.
  void step_for(double seconds);
  // Advances to exactly simulated time `t` (s): whole steps, then one shorter step for the remainder.
  void advance_to(double t);

  // Starts lowering the pedestal `delay_s` from now (simulated time). A second call is ignored.
  void schedule_pedestal_retraction(double delay_s);
  bool pedestal_retraction_scheduled() const { return retract_at_ >= 0.0; }
  bool pedestal_clear() const;  // fully lowered

  // Applies a force/torque on the object for `duration`; false (with why) if it is out of bounds.
  bool perturb(const Perturbation& p, std::string* why = nullptr);
  bool perturbation_active() const;

  std::array<ServoReading, kNumMotors> read_servos() const;
  const Xm430Servo& servo(int motor) const { return servos_.at(motor); }

  ObjectState object_state() const;
  std::vector<GeomState> hand_geoms() const;   // palm, fingers, pedestal (not the object, not the floor)
  // Centre of finger i's (1..4) pad in the object frame, m (for slip measurement).
  Vec3 pad_in_object(int finger) const;
  // Number of contacts between the object and any hand geom.
  int object_hand_contacts() const;
  // Largest sliding speed (m/s) between finger i's (1..4) pad and the object over their contacts: the
  // relative velocity at the contact point projected on the contact plane (rolling and spinning about
  // the normal do not count). 0 without contact; *in_contact tells which.
  double pad_slip_speed(int finger, bool* in_contact = nullptr) const;
  // Mean position of finger i's (1..4) pad contacts with the object, hand frame, m; false without
  // contact. Truth, for diagnosis (where on the object each pad grips it).
  bool pad_contact_point(int finger, Vec3* point) const;

  double time() const;
  double timestep() const;
  int64_t steps() const { return steps_; }
  bool dropped() const { return dropped_; }
  bool diverged() const { return diverged_; }
  int64_t divergences() const { return divergences_; }
  // MuJoCo warnings raised in this simulation (instability, contact buffer overflow, ...).
  int64_t sim_warnings() const;
  const std::string& load_warning() const { return load_warning_; }
  const std::string& object_name() const { return object_; }
  const std::string& scene_path() const { return scene_path_; }
  // Lowest point of the object's collision geometry (hand frame z, m).
  double object_lowest_z() const;

  const mjModel_* model() const { return m_; }
  const mjData_* data() const { return d_; }
  // Edits model parameters that MuJoCo reads directly while stepping (masses and inertias, friction,
  // tendon friction: what a different build of the hand or a different object would have), before the
  // first step; derived constants (mj_setConst) are not recomputed. Throws SimError once stepping began,
  // and if `edit` is empty.
  void modify_model(const std::function<void(mjModel_*)>& edit);

 private:
  void resolve_ids();
  bool check_divergence();  // true if MuJoCo reset its state during the last step
  void update_pedestal();

  SimConfig config_;
  std::string object_;
  std::string scene_path_;
  std::string load_warning_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;

  std::array<Xm430Servo, kNumMotors> servos_;
  std::array<int, kNumMotors> actuator_{};
  std::array<bool, kNumMotors> spool_{};
  std::array<int, kNumMotors> palm_qpos_{};  // qpos/dof address for direct-drive motors
  std::array<int, kNumMotors> palm_dof_{};
  HandGoals goals_{};

  int object_body_ = -1;
  int object_qpos_ = -1;
  int pedestal_mocap_ = -1;
  std::array<int, 4> pad_geom_{};
  Vec3 pedestal_home_{};
  Vec3 object_home_{};
  double retract_at_ = -1.0;
  double retract_start_z_ = 0.0;

  Perturbation perturbation_;
  double perturbation_end_ = -1.0;

  int64_t steps_ = 0;
  bool dropped_ = false;
  bool diverged_ = false;
  int64_t divergences_ = 0;
  int64_t warnings_base_ = 0;
  std::array<int, 8> warning_seen_{};
};

}  // namespace fg::sim
