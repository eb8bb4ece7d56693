// The trajectories of several runs of one task side by side, and their mean: the paper's Fig. 8(a)
// ("the average trajectory of the object over 8 different trials"). Read from each run's
// trajectory.csv (simulator truth), so any run folder can be compared with any other.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace fg::controller {

struct RunTrajectory {
  std::string label;                 // the run folder's name, for the plot's legend
  std::vector<double> t;             // s since the run's first controller status, increasing
  std::vector<Eigen::Quaterniond> q; // truth orientation
  std::vector<Eigen::Vector3d> rpy;  // its roll, pitch, yaw, deg, one continuous series (no 360 or
                                     // pitch-90 jumps: continuous_rpy_deg)
  std::vector<Eigen::Vector3d> pos;  // truth position change since the first sample, mm
  std::vector<int> mode;             // plan_t.MODE_* active at each sample
};

// Reads RUN_DIR/trajectory.csv (write_trajectory_csv's columns). Throws std::runtime_error naming the file
// and line if it is missing, has no samples, or a line is malformed.
RunTrajectory read_run_trajectory(const std::string& run_dir);

// The mean of the runs every dt seconds, from 0 to the end of the shortest run (the paper's mean line
// also stops where the first trial finished), each run held at its last sample before that time: the
// positions averaged, the orientations as the normalised sum of their quaternions (signs aligned), its
// angles one continuous series. Empty if there are no runs. Throws std::invalid_argument if dt <= 0.
RunTrajectory mean_trajectory(const std::vector<RunTrajectory>& runs, double dt);

// Writes a PNG: roll/pitch/yaw (deg) and x/y/z (mm, change since the start) against time, every run thin
// and the mean thick (when there are two runs or more; each run's angles then drawn as the triple nearest
// the midpoint of its last drawn sample and the mean). *mean_until_s (if given): where the mean ends, s
// (-1 without one). Returns false if it could not be written.
bool plot_run_trajectories(const std::vector<RunTrajectory>& runs, const std::string& png_path,
                           const std::string& title, double* mean_until_s = nullptr);

}  // namespace fg::controller
