// Alg. 3 ObjectControl as a tick-driven state machine, with no transport in it.
//
// Every control tick the process hands it the newest pose estimate (tracker), the newest motor status
// (driver) and any plan reply; it returns the motor command to publish, at most one plan request to send,
// and its status. It never blocks: a plan is requested on one tick and used on the tick its reply
// arrives (in lockstep the process holds the tick's acknowledgement until the reply is in, so planning
// takes no simulated time).
//
// The loop, per goal of the sequence (paper, Alg. 3):
//   orientation: while dist_R(R_g, R) > tau_R: recover if |T - T_center| > tau_T; plan from R (Alg. 1);
//                take ONE modal action of at most sigma_R along the plan's first mode; perceive;
//                delta = dist_R(R', R); sigma_R <- sigma_R + lambda (sigma_R - delta)   (per mode)
//   translation (last, if the goal has a position): while |T_g - T| > tau_T: Alg. 2 step; act; perceive.
// It stops safely (holding the grasp, with a reason) on a stale or lost pose, an object that left the
// hand, planner silence or an error reply, a driver fault or stale status, or the task time limit.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fg/controller/goal.hpp"
#include "fg/modes/mode_executor.hpp"
#include "fglcm/controller_status_t.hpp"
#include "fglcm/hand_status_t.hpp"
#include "fglcm/object_pose_t.hpp"
#include "fglcm/plan_request_t.hpp"
#include "fglcm/plan_t.hpp"

namespace fg::controller {

struct ControlConfig {
  double rho = 0.2;                 // modal transition threshold, rad (paper: 0.2)
  double planner_step_deg = 1.0;    // planner's enumeration step, deg
  int variant = 1;                  // plan_request_t::VARIANT_* (1 = fast, 0 = paper)
  // Initial action sizes per mode (the paper lets them differ per mode). On the simulated Model Q the yaw
  // gait (palm stroke plus slip-to-square regrasp) and the roll ratchet (gravity swing) are most accurate
  // in 90 deg steps (docs/ARCHITECTURE.md "The controller"); smaller remainders are taken as they come.
  double sigma_rz_deg = 90.0;       // initial yaw action size sigma_R, deg
  double sigma_rx_deg = 90.0;       // initial roll action size sigma_R, deg
  double sigma_min_deg = 2.0;       // clamp of the adaptive sigma_R, deg
  double sigma_max_deg = 95.0;
  double lambda = 0.3;              // interpolant of the sigma_R update (0 = fixed step)
  double min_action_deg = 1.0;      // plan rotations smaller than this are skipped for the next mode, deg
  // Within this of theta = 0 (capped at tau_r) or theta = +-pi the z-x-z plan is ill-conditioned (psi
  // and phi large and nearly cancelling): the two yaws are merged into one, deg.
  double degenerate_theta_deg = 5.0;
  // A plan's first yaw psi is skipped, the roll taken first and psi merged into the yaw after it, when
  // that reordering moves the end by at most this (the angle between Rx(theta) Rz(psi) and
  // Rz(psi) Rx(theta), about |theta psi| for small angles), deg.
  double reorder_tol_deg = 0.5;
  double tau_r_deg = 3.0;           // goal orientation reached, deg
  // A goal some of whose distance is out of the gait's reach (the truck's, duck's and bunny's gaits only
  // yaw: the few degrees of tilt their grasp leaves stay) is reached once the nearest orientation the
  // gait reaches is within tau_r and the goal itself within this, deg; farther, the task stops with
  // planner_error. The paper held the sphere and the truck within +-5 deg of their goals (and the duck and
  // the bunny within +-10). At tau_r alone, a duck yaw goal in about one of five stopped 3.0 deg off
  // (scripts/fig11.sh, seeds 1 and 101), its grasp tilt just past the threshold.
  double reach_tau_r_deg = 5.0;
  // A translation that reached its position but left the orientation more than tau_r off gets one roll
  // of the rest about hand x, asked of the mode library in place (no plan, no recovery to the centre);
  // the goal ends after it as the thresholds then say. Alg. 3 as written translates last and stops.
  bool roll_after_translation = true;
  double tau_t_before_roll_mm = 1.0;  // the translation's threshold when that roll is to follow, mm
  // The distance of the goal test and of the measured step delta. The paper's dist_R (L2 of the
  // roll/pitch/yaw difference) is singular at pitch +-90 deg, where faces B and D lie (two orientations a
  // degree apart can be tens of degrees apart in it), so the geodesic angle is the default; true selects
  // dist_R as written.
  bool paper_distance = false;
  double tau_t_mm = 3.0;            // goal position reached, mm
  double recovery_tau_mm = 8.0;     // tau_T: recover when farther than this from T_center, mm
  double sigma_t_mm = 2.0;          // translation step sigma_T, mm
  bool center_from_grasp = true;    // T_center = the object's position after the initial grasp
  double center_x = 0.0, center_y = 0.0, center_z = -0.1;  // T_center if not from the grasp, m
  // Stale inputs hold first, then stop. No pose captured within pose_stale_ms has arrived, the tracker
  // reports a lost track, or the newest motor status is older than status_stale_ms: the controller stops
  // commanding motion at once (the last command stands, so the grasp force stays; the action is paused;
  // PHASE_HOLDING) and resumes the paused action when the inputs are fresh again. Stale for longer than
  // stale_hold_ms in all: it stops (STOP_STALE_POSE, STOP_LOST_TRACK or STOP_DRIVER_FAULT). 70 ms rides out
  // three missed frames (at 60 Hz the fourth is captured 66.7 ms after the last one) and, with a tick every
  // 16.7 ms, holds within 87 ms of the tracker's death (tests/e2e/kill_tracker.sh). The hold rides out a
  // stall of the whole machine: a 2-core VM was seen to stop every process for 57-95 ms, which, as an
  // immediate stop, ended a real-time run. 1000 ms also gives the tracker time to re-acquire a track lost in
  // a stall (about 0.7 s seen).
  double pose_stale_ms = 70.0;
  double status_stale_ms = 100.0;
  double stale_hold_ms = 1000.0;    // 0 = stop at once on stale inputs
  double plan_timeout_ms = 500.0;   // no plan reply within this stops the controller
  double settle_ms = 100.0;         // after an action, wait for a pose captured this much later
  double drop_distance_mm = 35.0;   // estimate this far from T_center = the object left the grasp
  double task_timeout_s = 900.0;    // stack time limit for the whole task, s
  double startup_timeout_s = 20.0;  // time to get a first pose and motor status, s
  int max_actions = 5000;
  // Rotation actions in a row that bring the orientation no closer to the goal (by progress_deg) before
  // the controller gives up on it: a goal outside what the hand's modes reach (the cube is only held
  // near a square tilt, so a 40 deg tilt comes undone at the next regrasp) would otherwise loop until
  // the task time limit. 0 = never.
  int no_progress_actions = 10;
  double progress_deg = 1.0;
  // The same for translations, in recovery and in the translate phase: no_progress_actions of them in a
  // row that bring the object no closer (by progress_mm) stop the controller. A sphere that crept up the
  // pads in a roll was sent down 2 mm at a time from its grip floor 460 times, until the task limit.
  double progress_mm = 0.5;
  // A goal farther than tau_r from every orientation the mode library can leave the object held in
  // (ModeExecutor::hold_distance: for the cube, a square orientation at any yaw, or rolled about 1-2's
  // axle at most the gait's goal_roll_band from one) is refused when the controller is made, before
  // anything moves. Off, such a goal is tried: of 10 random goals (seeds 1001-1010), none was reached
  // and 6 ended with the cube dropped. A goal with a translation must also be one a translation keeps
  // (ModeExecutor::translate_hold_distance: for the cube, square to the hand, yaw a multiple of 90 deg):
  // translated last (Alg. 3), 17 random goals yawed 5-44 deg off square, each with a random translation,
  // ended 3.7-50 deg off (lockstep, through the stack), 13 of them more than 6.9 deg.
  bool refuse_unholdable_goals = true;
};

// Inputs of one tick. Each sample carries the stack time it was published at.
struct TickInput {
  int64_t now_utime = 0;
  std::optional<fglcm::object_pose_t> pose;     // newest pose whose publish time has passed
  // Capture time of the newest pose received at all (its publish time may not have come yet), 0 if none:
  // the tracker's liveness. Left 0, the usable pose's capture time stands in.
  int64_t newest_capture_utime = 0;
  std::optional<fglcm::hand_status_t> status;   // newest motor status
  std::optional<fglcm::plan_t> plan;            // a plan reply that arrived since the last tick
};

struct TickOutput {
  modes::MotorCommand command;
  bool send_command = false;                    // false until the driver has reported once
  std::optional<fglcm::plan_request_t> plan_request;
  fglcm::controller_status_t status{};
  std::vector<std::string> events;              // notable happenings, for the log
  bool finished = false;                        // DONE or STOPPED: the process may exit
};

class ObjectControl {
 public:
  ObjectControl(ControlConfig config, std::vector<Goal> goals, std::unique_ptr<modes::ModeExecutor> executor);

  TickOutput tick(const TickInput& in);

  // "" if every goal is within tau_r of an orientation the modes reach from start (hand frame;
  // ModeExecutor::reach_distance), else why not, naming the goal and the nearest reachable orientation.
  // The task check runs it with the start it is given: a gait without rolls turns the object only about
  // hand z (the truck's, duck's and bunny's, within the palm's range).
  // A goal with a translation must also keep its orientation through the translation from this start
  // (ModeExecutor::translate_reach_distance: without yaw regrasps, within palm_back_before_take of its yaw).
  std::string unreachable_goal(const Eigen::Quaterniond& start) const;

  int8_t phase() const { return phase_; }
  int8_t stop_reason() const { return stop_reason_; }
  const std::string& stop_text() const { return stop_text_; }
  bool succeeded() const { return phase_ == fglcm::controller_status_t::PHASE_DONE; }
  // Goals reached so far (a sequence counts each).
  int goals_reached() const { return goals_reached_; }
  const fglcm::controller_status_t& last_status() const { return status_; }
  // Holds on stale inputs: whether one is on, how many began, their total and longest length.
  bool holding() const { return hold_start_utime_ >= 0; }
  const std::string& hold_text() const { return hold_text_; }  // why the current (or last) hold began
  int64_t holds() const { return n_holds_; }
  double hold_time_s() const { return hold_time_total_us_ * 1e-6; }
  double longest_hold_ms() const { return longest_hold_us_ * 1e-3; }
  // The age of the newest pose (now - its capture time) at each tick from the grasp to the end: the
  // tracker's latency and gaps as the controller sees them, against pose_stale_ms. q in [0, 1]; -1 before
  // the first such tick. 1 ms bins up to 2 s (older ages count as 2 s).
  double pose_age_ms(double q) const;
  double pose_age_max_ms() const { return pose_age_max_us_ * 1e-3; }
  double plan_time_total_s() const { return plan_time_total_us_ * 1e-6; }
  int64_t plan_replies() const { return plan_replies_; }

  // Asks for a safe stop from outside (signal): holds and reports STOP_USER.
  void request_stop(int8_t reason, const std::string& text);

  // How far the end of Rz(phi) Rx(theta) Rz(psi) moves when the roll goes first (rad).
  static double reorder_error(double psi, double theta);

 private:
  enum class Step { kNeedPlan, kAwaitPlan, kActing, kSettling };
  struct Estimate {
    Eigen::Quaterniond r;
    Eigen::Vector3d t;
    int64_t capture_utime;
  };

  void stop(int8_t reason, const std::string& text, TickOutput* out);
  bool check_safety(const TickInput& in, TickOutput* out);
  // Stale or lost pose, or stale motor status (once started): why, and the stop reason if it lasts.
  bool stale_inputs(const TickInput& in, std::string* why, int8_t* reason) const;
  void end_hold(int64_t now, TickOutput* out);
  // The mode executor's clock: stack time with the holds taken out, so a paused action resumes where it
  // paused (its ramps and waits do not jump by the hold). Monotonic; a time inside a hold maps to its start.
  int64_t exec_time(int64_t t) const;
  void run_phase(const TickInput& in, const Estimate& est, TickOutput* out);
  void begin_goal(TickOutput* out);
  // A plan from the estimate to the goal's orientation, or to `aim` if given, and to `target`.
  void request_plan(const Estimate& est, bool translation, const Eigen::Vector3d& target, TickOutput* out,
                    const Eigen::Quaterniond* aim = nullptr);
  void on_plan(const fglcm::plan_t& plan, const Estimate& est, const TickInput& in, TickOutput* out);
  void start_action(int8_t mode, double magnitude, const Estimate& est, const TickInput& in, TickOutput* out);
  void on_action_done(const Estimate& before, const Estimate& after, TickOutput* out);
  double& sigma_for(modes::Mode m);
  double distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) const;
  // The first goal farther than tau_r from the nearest orientation distance_to gives it (rad, and that
  // orientation), as "goal N (LABEL) WHAT is D deg from it ...", or "".
  std::string first_far_goal(const std::function<double(const Goal&, Eigen::Quaterniond*)>& distance_to,
                             const char* what) const;
  // Whether a goal is translated after its orientation is reached (farther than tau_T, or to a position).
  bool translated(const Goal& g) const;
  // Where t is from T_center in y and z (x is not controlled: the Model Q cannot translate along it).
  Eigen::Vector3d off_centre(const Eigen::Vector3d& t) const;
  modes::PoseEstimate to_pose(const fglcm::object_pose_t& p) const;
  modes::MotorStatus to_motors(const fglcm::hand_status_t& s) const;
  void fill_status(const TickInput& in, TickOutput* out);

  ControlConfig cfg_;
  std::vector<Goal> goals_;
  std::unique_ptr<modes::ModeExecutor> exec_;

  int8_t phase_ = fglcm::controller_status_t::PHASE_WAITING;
  int8_t stop_reason_ = fglcm::controller_status_t::STOP_NONE;
  std::string stop_text_;
  Step step_ = Step::kNeedPlan;
  size_t goal_index_ = 0;
  int goals_reached_ = 0;
  // Actions in a row that left an error no lower than its best so far by `step`.
  struct ProgressWatch {
    double best = 0.0;
    int without = 0;
    void reset();
    // Counts one action that left `err`; true once `limit` (> 0) of them in a row made no progress.
    bool stalled(double err, double step, int limit);
  };
  ProgressWatch rotation_progress_;     // rotation error to the current goal
  bool rolled_after_translation_ = false;  // this goal's one roll in place after its translation
  int refine_steps_ = 0;                   // translations within tau_t taken to get closer before it
  bool near_as_reached_ = false;        // this goal's rest is out of the gait's reach: reached as near as it goes
  bool recovery_skip_said_ = false;     // a gait without translations: its skipped recovery was logged
  // Translation error to the current target (recovery: T_center in y and z; the translate phase: the
  // goal position), counted afresh in each phase entered.
  ProgressWatch translation_progress_;
  int8_t trans_progress_phase_ = -1;
  int64_t start_utime_ = -1;
  int64_t request_id_ = 0;
  int64_t request_utime_ = 0;
  int64_t action_end_utime_ = 0;
  modes::Action action_;
  std::optional<Estimate> before_action_;
  std::optional<Estimate> latest_;
  Eigen::Vector3d center_ = Eigen::Vector3d(0, 0, -0.1);
  double sigma_rz_ = 0.0, sigma_rx_ = 0.0, sigma_t_ = 0.0;
  int64_t n_actions_ = 0, n_recoveries_ = 0, plans_requested_ = 0, plan_replies_ = 0;
  double plan_time_total_us_ = 0.0, last_plan_time_us_ = 0.0;
  int8_t active_mode_ = 0;
  std::string exec_phase_;
  modes::MotorCommand last_command_{};
  bool have_command_ = false;
  fglcm::controller_status_t status_{};
  int64_t tick_count_ = 0;
  struct Hold {
    int64_t start, end;
  };
  int64_t hold_start_utime_ = -1;   // the open hold's start, -1 if none
  std::string hold_text_;
  std::vector<Hold> recent_holds_;  // closed holds of the last seconds, oldest first
  int64_t old_holds_us_ = 0;        // total of the closed holds before those
  int64_t n_holds_ = 0, hold_time_total_us_ = 0, longest_hold_us_ = 0;
  std::vector<int64_t> pose_age_hist_ = std::vector<int64_t>(2001, 0);  // ticks per ms of pose age
  int64_t pose_ages_ = 0, pose_age_max_us_ = 0;
};

// dist_R (the paper's roll/pitch/yaw distance) and the geodesic angle, rad.
double paper_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

const char* phase_name(int8_t phase);
const char* stop_reason_name(int8_t reason);

}  // namespace fg::controller
