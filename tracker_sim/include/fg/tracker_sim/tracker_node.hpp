// The tracker_sim process's logic without its transport: per camera frame, render the synthetic D415 from
// the newest simulator truth (only to render), run the tracker on the images, and produce the object_pose_t
// to publish (capture time = the truth's simulated time, publish time = capture + pipeline latency), plus the
// low-resolution monitoring preview and sample PNG frames on request.
#pragma once

#include "fg/tracker_sim/synthetic_camera.hpp"
#include "fg/tracker_sim/tracker.hpp"
#include "fglcm/camera_preview_t.hpp"
#include "fglcm/object_pose_t.hpp"
#include "fglcm/sim_truth_t.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace fg::tracker_sim {

class SampleWriter;

// The tracker's initial prior from the command line's --start and --prior-position: a cube face letter A-F
// (the cube convention; A is the scenes' placement) or a unit quaternion w,x,y,z (fg::parse_orientation, as
// the controller reads its --start) at that position, or nullopt for "search"
// (the orientation searched from the position alone). Throws std::invalid_argument naming the bad text.
std::optional<Eigen::Isometry3d> parse_start_prior(const std::string& start, const std::string& prior_position,
                                                   Eigen::Vector3d* position_out);

struct NodeConfig {
  std::string object = "cube";
  CameraPlacement placement;
  D415Config camera;
  TrackerConfig tracker;
  uint64_t seed = 1;
  double latency_ms = 35.0;     // camera exposure + transfer + network inference, ms (se(3)-TrackNet ~11 ms)
  double max_truth_age_ms = 30.0;  // older truth: no frame this tick (counted stale), ms
  std::optional<Eigen::Isometry3d> prior_pose_H;  // known placement; else a search from prior_position_H
  Eigen::Vector3d prior_position_H{0.0, 0.0, -0.13};
  std::string frames_dir;       // sample PNG frames written here when non-empty
  int frame_every = 60;         // one sample frame every this many camera frames
};

struct NodeCounts {
  int64_t frames = 0;            // camera frames rendered and tracked
  int64_t truth_rejected = 0;    // truth messages that could not be rendered (wrong object, off camera, ...)
  int64_t truth_stale = 0;       // ticks without fresh truth
  int64_t lost_frames = 0;       // frames published in LOST or REINIT
  int64_t coasted_frames = 0;    // frames in TRACKING whose registration was rejected: the last estimate
                                 // again, with the capture time of the image it came from
  int64_t skipped_geoms = 0;     // geoms of unsupported types left out of the render
  int64_t frames_written = 0;    // sample PNG frames written (off the frame path: see SampleWriter)
  int64_t samples_skipped = 0;   // sample frames not taken because the previous one was still being written
  int64_t samples_failed = 0;    // sample frames that could not be written
  // Scoring against the truth that was rendered (never used by the estimate): fresh estimates in TRACKING
  // (a repeated one, coasted_frames, is not scored again).
  int64_t scored = 0;
  double sum_err_mm = 0;
  double sum_err_deg = 0;
  double max_err_mm = 0;
  double max_err_deg = 0;
};

class TrackerNode {
 public:
  // Throws std::runtime_error / std::invalid_argument on an unusable mesh or configuration.
  TrackerNode(ObjectMesh mesh, NodeConfig cfg);
  ~TrackerNode();
  // Waits for the sample frame being written, if any, and updates counts() (call before the final report).
  void flush_samples();
  // The last sample frame that could not be written, and why (empty: none).
  std::string sample_error() const;

  // One camera frame at stack time now_utime. truth: the newest accepted truth (nullptr if none), received
  // truth_age_ms ago. sim_truth_t.utime is simulated time: in lockstep that is the stack time and the capture
  // time is the truth's; in real time the capture time is now (the image is taken when rendered).
  // Returns the pose to publish, or nullopt when no frame could be taken (no, stale or rejected truth).
  std::optional<fglcm::object_pose_t> on_frame(int64_t now_utime, const fglcm::sim_truth_t* truth,
                                               double truth_age_ms, bool lockstep);
  // The downsampled view of the last good truth with the latest estimate (for CAMERA_PREVIEW).
  std::optional<fglcm::camera_preview_t> make_preview();

  [[nodiscard]] const NodeCounts& counts() const { return counts_; }
  [[nodiscard]] const std::string& last_error() const { return last_error_; }
  [[nodiscard]] TrackState state() const { return tracker_.state(); }
  [[nodiscard]] const TrackResult& last_result() const { return last_result_; }
  [[nodiscard]] double last_cpu_ms() const { return last_cpu_ms_; }
  // The scene the last frame was rendered from (the converted truth), if any.
  [[nodiscard]] const std::optional<SceneTruth>& last_scene() const { return last_scene_; }

 private:
  NodeConfig cfg_;
  SyntheticD415 camera_;
  SyntheticD415 preview_camera_;
  std::unique_ptr<SampleWriter> samples_;  // sample PNG frames when frames_dir is set
  PoseTracker tracker_;
  RgbdFrame frame_;
  NodeCounts counts_;
  std::string last_error_;
  TrackResult last_result_;
  std::optional<SceneTruth> last_scene_;
  int64_t last_truth_step_ = -1;
  int64_t last_capture_utime_ = 0;
  double last_cpu_ms_ = 0;
  void update_sample_counts();
};

}  // namespace fg::tracker_sim
