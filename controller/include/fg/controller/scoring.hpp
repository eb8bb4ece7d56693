// Scoring a run from its LCM log, with simulator truth: the only place outside tracker_sim's renderer
// where SIM_TRUTH is read. Produces summary.json's figures, the trajectory table and plots.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "fg/controller/goal.hpp"

namespace fg::controller {

struct TrajectorySample {
  double t = 0.0;                   // s since the first controller status
  Eigen::Quaterniond truth_r;       // simulator truth
  Eigen::Vector3d truth_t;
  bool has_estimate = false;
  Eigen::Quaterniond est_r;         // newest tracker estimate at that time
  Eigen::Vector3d est_t;
  int8_t phase = 0;                 // controller_status_t.PHASE_*
  int8_t mode = 0;                  // plan_t.MODE_*
  int goal_index = 0;
};

struct GoalResult {
  std::string label;
  bool reached = false;             // the controller declared it reached
  double reached_t = -1.0;          // s
  double err_deg = -1.0;            // truth geodesic error to the goal when reached (at the capture time of the
                                    // estimate the controller judged it on; not reached: at the end), deg
};

struct Score {
  std::vector<TrajectorySample> samples;  // at the controller's rate
  std::vector<GoalResult> goals;
  double final_err_deg = -1.0;      // truth error to the last goal where the task ended (done or stopped), deg
  double final_pos_err_mm = -1.0;   // to the position goal if any, else drift from the grasp position, mm
  double tracker_err_deg = -1.0;    // median estimate-vs-truth angle (at capture time), deg
  double tracker_err_mm = -1.0;     // median estimate-vs-truth distance, mm
  double total_time_s = 0.0;        // stack time from the first to the last controller status, s
  double wall_time_s = 0.0;         // wall time over the same span (the log's receive times), s
  double realtime_factor = 0.0;     // total_time_s / wall_time_s: 1 in real time, the speed-up in lockstep
  bool dropped = false;             // truth says the object fell
  int64_t n_truth = 0, n_poses = 0, n_status = 0;
  int64_t n_actions = 0, n_regrasps = 0, n_recoveries = 0, overruns = 0;
  int64_t holds = 0;                // holds on stale inputs (PHASE_HOLDING entered), count
  double hold_time_s = 0.0;         // stack time spent in them, s
  int8_t last_phase = 0, stop_reason = 0;
};

// Reads the log and scores it against the goals (in order). Throws std::runtime_error if the log cannot be
// read.
Score score_log(const std::string& log_path, const std::vector<Goal>& goals);

// Writes a PNG of roll/pitch/yaw (deg) and x/y/z (mm) against time, truth solid and estimate dotted, the
// active mode shaded (as the paper's Fig. 8). Returns false if it could not write.
bool plot_trajectory(const Score& s, const std::string& png_path, const std::string& title);

// Roll/pitch/yaw (deg, extrinsic X-Y-Z) of each orientation, as one continuous series for a plot: each
// angle unwrapped from the last, and near pitch +-90 deg, of the two triples that name the orientation,
// (r, p, y) and (r + 180, 180 - p, y + 180), the one nearer the last. Taken as it comes, a cube on face B
// (pitch about 90) showed roll and yaw jumping 180 deg and back, though it had not moved.
std::vector<Eigen::Vector3d> continuous_rpy_deg(const std::vector<Eigen::Quaterniond>& q);
// The roll/pitch/yaw (deg) of q nearest near_deg, of the same choices (to plot one series beside another).
Eigen::Vector3d rpy_deg_near(const Eigen::Quaterniond& q, const Eigen::Vector3d& near_deg);

// Axis ticks for a plot: the multiples of a round step (1, 2 or 5 times a power of ten) within [lo, hi], about
// target of them, and in *decimals the digits after the point their labels need. Empty for a span that is
// not finite and positive.
std::vector<double> nice_ticks(double lo, double hi, int target, int* decimals);
bool write_trajectory_csv(const Score& s, const std::string& csv_path);

}  // namespace fg::controller
