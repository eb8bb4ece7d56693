// The contract between the controller (Alg. 3 ObjectControl) and the mode library (the paper's
// robot.mode_action()): execute ONE modal action on the Model Q as a non-blocking state machine stepped
// once per control tick. Inputs are only what the real robot has: the tracker's pose estimate and the
// motor-level status the Dynamixel servos report. Never simulator truth.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Geometry>

namespace fg::modes {

inline constexpr int kNumMotors = 4;  // hand_command_t order: 0 rotary-pair differential, 1 finger 3,
                                      // 2 finger 4, 3 palm rotary joint

// What the servos report (from hand_status_t).
struct MotorStatus {
  int64_t utime = 0;                            // stack time of the bus read, us
  std::array<double, kNumMotors> position{};    // rad
  std::array<double, kNumMotors> velocity{};    // rad/s
  std::array<double, kNumMotors> current{};     // A
  std::array<int8_t, kNumMotors> hardware_error{};
  bool driver_ok = false;                       // driver_state == DRIVER_OK (or STARTING before the first command)
};

// The tracker's estimate (from object_pose_t), hand frame.
struct PoseEstimate {
  int64_t capture_utime = 0;                    // us
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double quality = 0.0;                         // 0..1
  bool valid = false;                           // tracking_state == TRACKING
};

// What to send (to hand_command_t).
struct MotorCommand {
  std::array<double, kNumMotors> goal_position{};     // rad
  std::array<bool, kNumMotors> torque_enable{};
  std::array<double, kNumMotors> current_limit{};     // A, 0 = driver default
  std::array<double, kNumMotors> profile_velocity{};  // rad/s, 0 = driver default
};

// The modes (values equal plan_t::MODE_*).
enum class Mode : int8_t { kNone = 0, kRotZ = 1, kRotX = 2, kTransY = 3, kTransZ = 4 };

struct Action {
  Mode mode = Mode::kNone;
  double magnitude = 0.0;  // signed: rad for rotations (about hand z / x), m for translations (along y / z)
};

enum class Status { kRunning, kDone, kFailed };

struct StepResult {
  Status status = Status::kRunning;
  MotorCommand command;     // always filled: the command to publish this tick
  std::string phase;        // human-readable sub-phase, e.g. "yaw: regrasp 3-4 close"
  std::string failure;      // why, when status == kFailed
};

class ModeExecutor {
 public:
  virtual ~ModeExecutor() = default;
  // From an open hand with the object placed between the fingers: take the canonical grasp.
  virtual void begin_grasp(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors) = 0;
  // Begin one modal action from the current (held) state.
  virtual void begin_action(const Action& action, int64_t utime, const PoseEstimate& pose,
                            const MotorStatus& motors) = 0;
  // One control tick: returns the command to publish and whether the grasp/action is done.
  virtual StepResult step(int64_t utime, const PoseEstimate& pose, const MotorStatus& motors) = 0;
  // Hold the current grasp still (used when the controller stops safely).
  virtual MotorCommand hold(const MotorStatus& motors) const = 0;
  // Finger-gait regrasps performed so far (hand-overs between the opposing pairs).
  virtual int64_t regrasps() const = 0;
  // How far (rad) an orientation (hand frame) is from the nearest one the modes can leave the object
  // held in, and that nearest orientation; 0 (and the orientation itself) where any can be. The
  // controller refuses a goal farther than its goal threshold: no sequence of actions ends within it.
  virtual double hold_distance(const Eigen::Quaterniond& orientation, Eigen::Quaterniond* nearest = nullptr) const {
    if (nearest) *nearest = orientation;
    return 0.0;
  }
  // How far (rad) a goal is from the nearest orientation the modes can bring the object to from start
  // (both hand frame), and that orientation: hold_distance where the modes reach every held orientation;
  // more where the object's gait lacks a mode (a gait without rolls only turns it about hand z).
  virtual double reach_distance(const Eigen::Quaterniond& start, const Eigen::Quaterniond& goal,
                                Eigen::Quaterniond* nearest = nullptr) const {
    (void)start;
    return hold_distance(goal, nearest);
  }
  // What limits that reach beyond what can be held, in words ("" if nothing): said with a refusal.
  virtual std::string reach_limits() const { return ""; }
  // Whether the object's gait has this mode at all (false: an action of it fails before anything moves).
  virtual bool has_mode(Mode /*mode*/) const { return true; }
  // Whether a small roll asked where a translation has left the object is made there, the translation
  // kept (false: a roll may move the object back to where rolls are made).
  virtual bool rolls_in_place() const { return false; }
  // How far (rad) an orientation is from the nearest one a translation leaves the object in, and that
  // orientation; 0 (and the orientation itself) where a translation keeps any. A goal with a translation
  // is reached first in orientation, then translated (the paper's Alg. 3, which does not re-orient
  // after it), so the controller refuses such a goal farther than its goal threshold.
  virtual double translate_hold_distance(const Eigen::Quaterniond& orientation,
                                         Eigen::Quaterniond* nearest = nullptr) const {
    if (nearest) *nearest = orientation;
    return 0.0;
  }
  // Why a translation ends in those orientations, in words ("" if it keeps any): said with a refusal.
  virtual std::string translate_hold_limits() const { return ""; }
  // The same from a start (hand frame), where what a translation keeps depends on it: a gait without yaw
  // regrasps turns the palm back to zero before 3-4 take the object for the step, and with it the yaw the
  // palm gave it (nearest: where the translation leaves it). By default translate_hold_distance; its
  // limits are said by translate_reach_limits.
  virtual double translate_reach_distance(const Eigen::Quaterniond& start, const Eigen::Quaterniond& goal,
                                          Eigen::Quaterniond* nearest = nullptr) const {
    (void)start;
    return translate_hold_distance(goal, nearest);
  }
  virtual std::string translate_reach_limits() const { return translate_hold_limits(); }
  // Each decision of the executor as a line of text (phases ended, checks, recoveries), for a log; by
  // default none.
  virtual void set_trace(std::function<void(const std::string&)> /*trace*/) {}
};

}  // namespace fg::modes
