// Characterization of the Model Q's safe modes in simulation (mode_characterize): the executor drives the
// simulated hand from tracker-like pose estimates and motor status (SimRig); every figure here is
// measured from simulator truth. Suites:
//   steps       per-mode displacement from the canonical grasp (small and 90 deg steps, translations),
//               cumulative yaw and roll in each direction
//   fig7        the paper's regrasp characterization: start orientation perturbed about each axis within
//               +-0.5 rad, the grasp transferred to the other pair, reconfiguration per axis, rho estimate
//   acceptance  the issue's acceptance runs (360 deg each way, mixed sequence closed on the estimate,
//               small steps, translations, seeded randomised runs)
//   sequence    a user's sequence of steps from the canonical grasp (--sequence "yaw:+90x5,roll:-90")
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "fg/modes/frame_recorder.hpp"
#include "fg/modes/sim_rig.hpp"

namespace fg::modes {

// One executed modal step, measured from simulator truth.
struct StepRecord {
  std::string suite;
  std::string object;
  uint64_t seed = 0;
  int run = 0;                       // randomised run index (0 = nominal)
  int index = 0;                     // step index in its sequence
  Mode mode = Mode::kNone;
  double requested = 0.0;            // rad or m (what the executor was asked)
  double achieved = 0.0;             // rad or m, about/along the mode's axis
  Eigen::Vector3d twist = Eigen::Vector3d::Zero();  // rad, extrinsic x/y/z twists of the step
  Eigen::Vector3d dpos = Eigen::Vector3d::Zero();   // m, centre-of-mass displacement
  double duration = 0.0;             // s of simulated time
  bool ok = false;                   // executor reported done
  bool dropped = false;
  std::string failure;
  int64_t regrasps = 0;              // regrasps during this step
  double tilt_after = 0.0;           // rad: after the step, the angle between hand z and the object's
                                     // nearest axis (how far it is from sitting square; the cube's figure)
  Eigen::Vector2d tilt_xy = Eigen::Vector2d::Zero();  // rad: that tilt about hand x and hand y
};

struct Fig7Record {
  std::string object;
  char axis = 'z';                   // perturbation axis (hand frame): x roll, y pitch, z yaw
  std::string method;                // "stand" (placed perturbed, 3-4 take then 1-2) or "palm" (1-2 -> 3-4)
  double perturbation = 0.0;         // rad
  Eigen::Vector3d before = Eigen::Vector3d::Zero();  // rad, twists of the held orientation before transfer
  Eigen::Vector3d after = Eigen::Vector3d::Zero();   // rad, after the transfer (vs the canonical orientation)
  bool success = false;              // transferred and held, not dropped
  std::string failure;
};

struct ModeSummary {
  std::string label;                 // e.g. "yaw +5 deg"
  Mode mode = Mode::kNone;
  double requested = 0.0;
  int n = 0;
  int failures = 0;
  double mean = 0.0, stddev = 0.0;   // achieved, rad or m
  double mean_abs_error = 0.0;
  double coupling = 0.0;             // mean |off-axis rotation| (rad) for rotations, mean |off-axis
                                     // translation| (m) for translations
  double mean_duration = 0.0;        // s
  double mean_tilt = 0.0;            // rad: mean tilt from square after the step (tilt_from_square)
};

struct CharacterizeOptions {
  std::string object = "cube";
  uint64_t seed = 1;
  bool noise = true;
  int randomised_runs = 20;
  std::string models_dir;
  std::string scene_file;
  std::function<void(const std::string&)> log;  // progress lines (may be empty)
  bool trace = false;                           // executor decision trace through log
  // Pose-estimate latency in control frames (1/60 s), drawn per frame in [min, max]; 0 = the rig's default
  // (1-2). The stack's tracker publishes 35 ms after capture: its estimates reach the controller 3 frames
  // late, which mode_characterize uses by default.
  int min_latency_frames = 0, max_latency_frames = 0;
  std::optional<GaitConfig> gait;  // gait parameters of every run (unset: gait_for(object))
  std::vector<std::pair<Mode, double>> sequence;  // the sequence suite's steps (rad, m)
  // The sequence and random suites' runs with the object's mass and friction, the pads' friction and
  // the tendons' friction varied as in the acceptance suite's randomised runs (seeded per run).
  bool randomise = false;
  // Pictures of the hand in motion through every run (unset: none), captioned with the block, the step
  // and the mode library's phase.
  std::shared_ptr<FrameRecorder> frames;
};

// One control tick of the sequence suite's run: simulator truth (the object's body frame), the pose
// estimate the mode library had then, and the mode of the step under way (kNone in the grasp).
struct TracePoint {
  double t = 0.0;  // simulated s
  Eigen::Quaterniond truth_q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d truth_p = Eigen::Vector3d::Zero();
  bool has_estimate = false;
  Eigen::Quaterniond est_q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d est_p = Eigen::Vector3d::Zero();
  Mode mode = Mode::kNone;
};

struct CharacterizeResult {
  std::vector<StepRecord> steps;
  std::vector<Fig7Record> fig7;
  std::string pose_source;
  // Largest cumulative rotation/translation reached in each direction (truth), rad / m.
  double yaw_pos = 0.0, yaw_neg = 0.0, roll_pos = 0.0, roll_neg = 0.0;
  double y_pos = 0.0, y_neg = 0.0, z_pos = 0.0, z_neg = 0.0;
  int drops = 0;
  int failures = 0;
  double rho_max = 0.0;              // largest perturbation (rad) every transfer survived, worst axis
  double rho_est = 0.0;              // rho_max scaled by the paper's safety ratio (0.2 / 0.5)
  double yaw_keep_band = 0.0;        // rad: largest yaw error a 1-2 -> 3-4 hand-over keeps (cube)
  // Acceptance figures (when run).
  double mixed_final_error = -1.0;   // rad
  double yaw_s_per_90 = 0.0, roll_s_per_90 = 0.0;
  int randomised_runs = 0, randomised_drops = 0;
  // The random suite: sequences run, with a drop, with a step that failed (refused or stopped, held).
  int random_sequences = 0, random_drops = 0, random_failures = 0;
  std::vector<std::string> notes;
  std::vector<TracePoint> trajectory;  // the sequence suite's run, every control tick (other suites: empty)
};

void run_steps_suite(const CharacterizeOptions& o, CharacterizeResult* r);
void run_fig7_suite(const CharacterizeOptions& o, CharacterizeResult* r);
void run_acceptance_suite(const CharacterizeOptions& o, CharacterizeResult* r);
void run_sequence_suite(const CharacterizeOptions& o, CharacterizeResult* r);
// randomised_runs sequences of random_steps random steps each from the canonical grasp (yaw or roll of
// 5-180 deg in 5 deg steps, y of 2-8 mm, z of 2-6 mm, either sign; seeded from o.seed): what no fixed
// suite asks, to find the states in which a mode drops the object.
void run_random_suite(const CharacterizeOptions& o, CharacterizeResult* r, int random_steps = 6);
// The random suite's sequence number `run` (1-based) for seed `seed`.
std::vector<std::pair<Mode, double>> random_sequence(uint64_t seed, int run, int steps);

// A sequence of steps as text: comma-separated MODE:VALUE[xN], MODE one of yaw, roll (VALUE in deg, at
// most 360 in size), y, z (VALUE in mm, at most 20), N a repeat count 1-100; e.g. "yaw:+90x5,roll:-15,z:-5".
// Returns false with why (naming the bad item) on anything else.
bool parse_sequence(const std::string& text, std::vector<std::pair<Mode, double>>* out, std::string* why);

std::vector<ModeSummary> summarize(const std::vector<StepRecord>& steps, const std::string& suite);

// One criterion of issue 5's acceptance (written for the cube), judged from an acceptance suite's result.
struct AcceptanceLine {
  std::string criterion;  // what is asked, e.g. "yaw >= 360 deg each way through >= 4 regrasps, no drop"
  bool met = false;
  bool of_issue = true;   // false: a stricter figure of ours, reported beside the issue's criteria
  std::string figure;     // what was measured
};
// The issue's criteria in its order, then the stricter figures. Small steps: the 5 deg yaw over every
// such step; the 15 deg roll over the randomised runs' single steps (from a square and back to it);
// the steps suite's four chained 15 deg rolls each way are a stricter figure. Fig. 7: the yaw hand-over
// series keeps small errors and turns large ones toward square (the paper's words); that roll and pitch
// are kept through a transfer, as the paper's hand kept them, is the other stricter figure.
std::vector<AcceptanceLine> judge_acceptance(const CharacterizeResult& r);
const char* mode_name(Mode m);

// Outputs: CSV of steps and of Fig. 7 records; PNG plots (OpenCV drawing). Return false with why.
bool write_steps_csv(const std::string& path, const std::vector<StepRecord>& steps, std::string* why);
bool write_fig7_csv(const std::string& path, const std::vector<Fig7Record>& recs, std::string* why);
bool plot_fig7(const std::string& path, const std::vector<Fig7Record>& recs, const std::string& title, std::string* why);
bool plot_steps(const std::string& path, const std::vector<StepRecord>& steps, const std::string& title, std::string* why);

}  // namespace fg::modes
