// In-process lockstep rig for the mode library: the simulated Model Q (fg::sim::HandSim, 1 kHz physics)
// with the driver's command filter, servo status sampled at 200 Hz, a 60 Hz control tick running a
// ModeExecutor, and a pose estimate made from simulator truth through the PoseEstimate struct with
// tracker-like noise (Gaussian, per axis) and 1-2 frames of latency. Only this rig and the scoring read
// simulator truth; the executor sees the noisy, delayed estimate and the servo status.
//
// Used by mode_characterize and the modes tests; not linked into the controller.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "fg/modes/model_q_executor.hpp"
#include "fg/sim/hand_sim.hpp"
#include "fg/sim/motor_command.hpp"

namespace fg::modes {

struct PoseNoise {
  double position_sigma = 0.00075;          // m per axis (about +-1.5 mm at 2 sigma)
  double rotation_sigma = 1.0 * M_PI / 180;  // rad per axis (about +-2 deg at 2 sigma)
  int min_latency_frames = 1;               // frames of 1/60 s between capture and delivery
  int max_latency_frames = 2;
};

// Small physical variations of a run (uneven friction, tendon friction, mass), applied to the loaded
// model before the run.
struct Variation {
  double mass_scale = 1.0;              // object mass and inertia
  double object_friction_scale = 1.0;   // object sliding friction
  double pad_friction_scale[4] = {1.0, 1.0, 1.0, 1.0};  // each finger pad's sliding friction
  double tendon_frictionloss = 0.0;     // N, on each finger tendon
};

struct RigConfig {
  std::string object = "cube";
  std::string scene_file;   // overrides object/models_dir when set
  std::string models_dir;
  uint64_t seed = 1;
  PoseNoise noise;
  bool noise_enabled = true;
  Variation variation;
  double control_hz = 60.0;
  double status_hz = 200.0;
  double pedestal_delay_s = 0.9;  // support lowered this long after the grasp starts
  std::optional<GaitConfig> gait;  // gait parameters (unset: gait_for(object))
};

// What the observer sees each control tick (truth is for scoring only).
struct TickInfo {
  double time = 0.0;
  fg::sim::ObjectState truth;
  PoseEstimate estimate;
  MotorStatus motors;
  StepResult result;
};

class SimRig {
 public:
  explicit SimRig(const RigConfig& config);

  fg::sim::HandSim& sim() { return *sim_; }
  const fg::sim::HandSim& sim() const { return *sim_; }
  const RigConfig& config() const { return config_; }
  // The object's a-priori model (centre of mass from its CAD mass properties; yaw symmetry by name).
  ObjectModel object_model() const;
  // Start pose used by the canonical grasp: the cube a little below the pinch height (3-4 take it first
  // and lift it); other objects at their scene's placement (centre of mass just under the pinch axle).
  fg::sim::Pose canonical_start() const;
  // Gait parameters: RigConfig::gait when set, else those that suit the object (gait_for).
  GaitConfig gait_config() const;

  // Back to an open hand with the object at `start` on the support.
  void reset(const fg::sim::Pose& start);
  // Runs `ex` (already begun) at the control rate until it stops being busy or `timeout_s` of simulated
  // time has passed. Returns the last step result (kRunning on timeout).
  StepResult run(ModelQExecutor& ex, double timeout_s, const std::function<void(const TickInfo&)>& observer = {});
  // Grasp from the open hand (begin_grasp + run); schedules the support's removal.
  StepResult grasp(ModelQExecutor& ex, double timeout_s = 12.0,
                   const std::function<void(const TickInfo&)>& observer = {});
  // One modal action (begin_action + run).
  StepResult act(ModelQExecutor& ex, const Action& a, double timeout_s = 40.0,
                 const std::function<void(const TickInfo&)>& observer = {});
  // Holds the grasp for `seconds` (executor idle, commands = hold()).
  void idle(ModelQExecutor& ex, double seconds, const std::function<void(const TickInfo&)>& observer = {});

  // Latest delivered pose estimate and servo status (what the executor would get now).
  PoseEstimate estimate() const { return delivered_; }
  MotorStatus status() const { return status_; }
  int64_t utime() const;
  // Pose source description for reports.
  std::string pose_source() const;
  int64_t commands_rejected() const { return filter_.rejected(); }
  int64_t commands_clamped() const { return filter_.clamped(); }

 private:
  void apply_variation();
  void physics_until(double t);
  void sample_status();
  void capture_pose();
  void send(const MotorCommand& c);

  RigConfig config_;
  std::unique_ptr<fg::sim::HandSim> sim_;
  fg::sim::CommandFilter filter_;
  std::mt19937_64 rng_;
  int64_t seq_ = 0;
  double next_status_ = 0.0;
  double next_tick_ = 0.0;
  MotorStatus status_{};
  PoseEstimate delivered_{};
  std::deque<std::pair<int, PoseEstimate>> in_flight_;  // frames left until delivery, estimate
};

// Rotation of `q` (hand frame) expressed as extrinsic roll-pitch-yaw increments relative to `q0`, rad:
// the twist angles about hand x, y, z of q * q0^-1.
Eigen::Vector3d relative_twists(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q0);
Eigen::Quaterniond to_eigen(const fg::sim::Quat& q);

}  // namespace fg::modes
