// Render-and-compare 6D pose tracker (se(3)-TrackNet's scheme without the network): each frame the object mesh
// is rendered at the predicted pose (the tracker's own previous estimate, constant-velocity extrapolated), the
// visible model surface is sampled, and a Gauss-Newton solve aligns it to the observed depth (projective
// point-to-plane) and colour (photometric, with a gain/bias for unknown exposure). Occluders are gated out (an
// observation in front of the model is a finger, not a residual), residuals go through a Huber kernel.
//
// Hand-written rather than cv::rgbd::ICPOdometry or cv::ppf_match_3d::ICP: those take 3-34 ms per frame, fail
// most frames with finger occlusion at their defaults, and are depth-only, so a sphere's rotation and the
// sliding of a two-face view along its edge stay invisible (REFERENCE §5). The colour term fixes both.
#pragma once

#include "fg/tracker_sim/camera.hpp"
#include "fg/tracker_sim/mesh.hpp"
#include "fg/tracker_sim/rasterizer.hpp"
#include "fg/tracker_sim/synthetic_camera.hpp"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace fg::tracker_sim {

// Same codes as object_pose_t::STATE_*.
enum class TrackState : int8_t { kInitializing = 0, kTracking = 1, kLost = 2, kReinit = 3 };
const char* to_string(TrackState s);

struct TrackerConfig {
  bool use_colour = true;            // photometric term (off = depth-only ICP, blind to a sphere's spin)
  int max_model_points = 900;        // visible model pixels sampled per frame
  int iterations = 6;                // Gauss-Newton iterations per tracking frame
  int reinit_iterations = 14;        // per re-initialisation hypothesis
  int reinit_hypotheses_per_frame = 6;
  // While searching, this many distinct fits (the best and the next best) are refined every frame, not
  // only the best: a first fit is coarse. In a stack run the right pose's first fit scored 0.01 below a
  // pose 23 deg off, whose refinement slid 18 mm into a false lock (quality 0.5 for the whole run, where
  // a right track scores 0.99); kept and refined, the right one won on the next frame.
  int search_candidates = 3;
  double reinit_offset_m = 0.006;    // the local search also starts the anchor's orientation this far off
                                     // its position along each hand axis
  int global_hypotheses = 300;       // random orientations (plus the 24 cube rotations) of the global search
  int global_scores_per_frame = 10;  // orientations scored per frame (depth-only fit, then colour agreement)
  int global_keep = 3;               // best scored orientations refined after each sweep
  int search_model_points = 300;     // sample budget while scoring
  double occlusion_gate_m = 0.004;   // observed this much in front of the model: an occluder
  double background_gate_m = 0.012;  // observed this much behind the model: not the object
  double reinit_gate_m = 0.03;       // wider gates for the first re-initialisation iterations
  double huber_depth_m = 0.0015;     // Huber kernel width on point-to-plane residuals
  double depth_sigma_m = 0.001;      // depth residual scale for weighting
  double colour_sigma = 30.0;        // photometric residual scale, 8-bit levels
  double huber_colour = 15.0;        // Huber kernel width, levels
  double blur_sigma_px = 1.2;        // Gaussian blur of the observed grey image before gradients, px
  double ambient = 0.45;             // initial ring-light shading before the lighting fit
  double diffuse = 0.55;
  double light_ridge = 0.05;         // shrinkage of the directional-light estimate (per sample)
  double prior_rotation = 3e3;       // motion-prior stiffness on rotation, 1/rad^2 (in depth-weight units)
  double prior_translation = 1e6;    // motion-prior stiffness on translation, 1/m^2
  double coarse_prior_translation = 1e7;  // the same during depth-only (re-initialisation) iterations
  double damping = 1e-6;             // Levenberg damping relative to the Hessian diagonal
  int roi_margin_px = 10;            // read-out margin around the predicted object, px
  double inlier_m = 0.003;           // |point-to-plane| below this counts as support
  int min_inliers = 50;
  double lost_quality = 0.35;        // below: a bad frame
  int lost_after_bad_frames = 4;     // consecutive bad frames before the track is lost
  double reinit_quality = 0.6;       // a re-initialisation hypothesis must reach this ...
  int reinit_good_frames = 3;        // ... on this many consecutive frames
  double reinit_min_support = 0.85;  // ... with this share of unoccluded samples agreeing with the depth
  // When a searched pose first qualifies, its turns by the 24 rotations mapping the object's axes onto
  // signed axes are registered too and the best colour match taken: a box fits the depth equally well in
  // all 24, and the search alone locked a lettered cube 90 deg off.
  bool disambiguate_axes = true;
  double disambiguate_min_turn_deg = 20.0;  // ... only when that pose is this far from the last estimate
  double max_step_m = 0.008;         // an estimate this far from the prediction is rejected
  double max_step_deg = 40.0;
  double velocity_gain = 1.0;        // constant-velocity prediction gain (0 = none)
  // Frames carry their capture time: the prediction extrapolates the last inter-frame motion over the time
  // actually elapsed since the last estimate (frames dropped by a stall, a late frame), up to this many
  // times the span that motion was measured over; after more than two spans a fit must reach
  // reinit_quality. Frames without capture times (0) predict one span.
  double max_prediction_spans = 8.0;
};

struct TrackResult {
  TrackState state = TrackState::kInitializing;
  Eigen::Isometry3d pose_H = Eigen::Isometry3d::Identity();  // estimate (last good one when lost)
  double quality = 0;        // 0..1
  double residual_mm = 0;    // robust RMS point-to-plane residual of the inliers, mm
  int n_inliers = 0;
  int n_samples = 0;         // model points sampled
  int n_occluded = 0;        // samples hidden by something in front
  double colour_ncc = 0;     // normalised cross-correlation of model and observed grey
  bool accepted = false;     // this frame's registration updated the estimate
};

class PoseTracker {
 public:
  PoseTracker(ObjectMesh mesh, const PinholeCamera& cam, const Eigen::Isometry3d& T_H_C, TrackerConfig cfg = {});

  // Starts (or restarts) from a prior pose of the object in H (e.g. the nominal grasp): the first frames run the
  // re-initialisation search around it. Throws std::invalid_argument on a non-rigid pose.
  void initialize(const Eigen::Isometry3d& prior_pose_H);
  // Starts with only a position prior (e.g. where the object is put into the hand): the search then tries
  // orientations covering SO(3) (the 24 rotations of a cube, each at three yaws) until one fits.
  void initialize_search(const Eigen::Vector3d& prior_position_H);

  // Pixels the tracker wants read out from the next frame, to be captured at capture_utime (around its
  // prediction for that time, 0: one frame on; the whole image while searching or before initialisation).
  [[nodiscard]] cv::Rect requested_roi(int64_t capture_utime = 0) const;

  // Processes one frame. Pixels outside frame.roi are treated as no data.
  TrackResult update(const RgbdFrame& frame);

  [[nodiscard]] TrackState state() const { return state_; }
  // Capture time of the frame the current estimate came from (0 if frames carry no capture time).
  [[nodiscard]] int64_t estimate_capture_utime() const { return estimate_utime_; }
  [[nodiscard]] const TrackerConfig& config() const { return cfg_; }
  [[nodiscard]] const ObjectMesh& mesh() const { return mesh_; }

 private:
  struct Sample {
    Eigen::Vector3f p_O;  // model point, object frame
    Eigen::Vector3f n_O;  // model normal, object frame
    Eigen::Vector3f albedo;  // B, G, R albedo 0..1 (the texture)
    float colour_weight;     // photometric weight: fades out toward grazing views
  };
  struct Registration {
    Eigen::Isometry3d T_C_O = Eigen::Isometry3d::Identity();
    double quality = 0;
    double residual_mm = 0;
    int n_inliers = 0;
    int n_samples = 0;
    int n_occluded = 0;
    double ncc = 0;
    double support = 0;  // inliers / (inliers + contradicting samples)
  };
  struct Stats;

  void prepare_observation(const RgbdFrame& frame);
  void sample_model(const Eigen::Isometry3d& T_C_O, const cv::Rect& read_roi);
  Registration register_pose(const Eigen::Isometry3d& T_C_O_start, int iterations, bool wide, const RgbdFrame& frame,
                             bool allow_colour = true);
  Registration search_global(const RgbdFrame& frame);
  // Keeps the best of `others` that differ from `best` as runners-up for the next frame (search_candidates).
  void keep_runners_up(const Registration& best, std::vector<Registration> others);
  void accumulate(const Eigen::Isometry3d& T_C_O, double occ_gate, double bg_gate, bool use_colour,
                  const RgbdFrame& frame, Stats& st) const;
  void build_hypotheses();
  [[nodiscard]] Eigen::Matrix3d hypothesis_rotation(size_t index) const;
  TrackResult make_result(const Registration& r, bool accepted) const;
  // How many spans of the last inter-frame motion lie between the last estimate and a frame captured at t
  // (1 if either time is unknown), clamped to [0, max_prediction_spans].
  [[nodiscard]] double prediction_spans(int64_t t) const;
  // The estimate carried forward by that much of the last inter-frame motion.
  [[nodiscard]] Eigen::Isometry3d predict(double spans) const;
  // The best colour match among a qualifying searched pose turned by each axis rotation (in the object's
  // frame), registered from there; the pose itself if none matches better.
  Registration disambiguate(const Registration& found, const RgbdFrame& frame);

  ObjectMesh mesh_;
  PinholeCamera cam_;
  Eigen::Isometry3d T_H_C_;
  Eigen::Isometry3d T_C_H_;
  TrackerConfig cfg_;
  double radius_;

  TrackState state_ = TrackState::kInitializing;
  bool initialized_ = false;
  Eigen::Isometry3d estimate_C_ = Eigen::Isometry3d::Identity();  // last accepted, camera frame
  Eigen::Isometry3d velocity_C_ = Eigen::Isometry3d::Identity();  // last inter-frame motion (left delta)
  int64_t estimate_utime_ = 0;      // capture time of estimate_C_, 0 if unknown
  int64_t velocity_span_us_ = 0;    // the time velocity_C_ was measured over, 0 if unknown
  int bad_frames_ = 0;
  int good_reinit_frames_ = 0;
  Eigen::Isometry3d anchor_C_ = Eigen::Isometry3d::Identity();     // re-initialisation centre
  Eigen::Isometry3d candidate_C_ = Eigen::Isometry3d::Identity();  // best hypothesis so far
  bool have_candidate_ = false;
  std::vector<Eigen::Isometry3d> runners_up_;  // the next best distinct hypotheses, refined every frame
  struct LocalHypothesis {
    Eigen::Matrix3d R;         // relative to the anchor's orientation (camera frame)
    Eigen::Vector3d offset_H;  // start offset from the anchor's position, hand frame
  };
  std::vector<LocalHypothesis> hypotheses_;         // the local search around the anchor
  std::vector<Eigen::Matrix3d> global_hypotheses_;  // absolute orientations in H
  std::vector<Eigen::Matrix3d> axis_rotations_;     // the 24 rotations mapping axes onto signed axes
  bool global_search_ = false;
  size_t next_hypothesis_ = 0;
  int search_cycles_ = 0;
  std::vector<std::pair<double, Eigen::Isometry3d>> top_hypotheses_;  // global search: best scored so far
  int max_points_ = 0;  // sample budget of the current registration

  std::vector<Eigen::Vector3f> roi_vertices_;  // vertices whose projection bounds the read-out region
  ZBuffer zbuf_;
  std::vector<Eigen::Vector3f> verts_C_;
  std::vector<Sample> samples_;
  cv::Rect obs_roi_;   // region of the observed grey/gradient images (full-image coordinates)
  cv::Mat3f image_;    // blurred B, G, R, obs_roi_ sized (all three channels: hue-only textures have no luma)
  cv::Mat3f grad_x_;   // d image / du, levels per px
  cv::Mat3f grad_y_;
  // Lighting, estimated per registration: observed = albedo * (l0 + l1 cos(view) + (l2, l3, l4) . n), levels.
  // A ring light (l0, l1) plus an unknown directional light (first-order spherical harmonics): the room's
  // light shades a low-texture object enough to bias its pose if left out of the model.
  Eigen::Matrix<double, 5, 1> light_ = Eigen::Matrix<double, 5, 1>::Zero();
};

}  // namespace fg::tracker_sim
