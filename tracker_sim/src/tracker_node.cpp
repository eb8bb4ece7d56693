// tracker_sim's per-frame logic (see tracker_node.hpp).
#include "fg/tracker_sim/tracker_node.hpp"

#include "fg/common/parse.hpp"
#include "fg/tracker_sim/sample_writer.hpp"

#include "fg/tracker_sim/truth_input.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace fg::tracker_sim {

namespace {

D415Config preview_config(const D415Config& c) {
  D415Config p = c;
  p.width = fglcm::camera_preview_t::WIDTH;
  p.height = fglcm::camera_preview_t::HEIGHT;
  return p;
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace

TrackerNode::TrackerNode(ObjectMesh mesh, NodeConfig cfg)
    : cfg_(std::move(cfg)),
      camera_(mesh, cfg_.camera, camera_pose_in_hand(cfg_.placement), cfg_.seed),
      preview_camera_(mesh, preview_config(cfg_.camera), camera_.T_H_C(), cfg_.seed + 1),
      tracker_(mesh, camera_.intrinsics(), camera_.T_H_C(), cfg_.tracker) {
  if (!(cfg_.latency_ms >= 0 && cfg_.latency_ms < 1000)) throw std::invalid_argument("latency must be 0..1000 ms");
  if (cfg_.frame_every < 1) throw std::invalid_argument("frame_every must be >= 1");
  if (cfg_.prior_pose_H) {
    tracker_.initialize(*cfg_.prior_pose_H);
  } else {
    tracker_.initialize_search(cfg_.prior_position_H);
  }
  if (!cfg_.frames_dir.empty()) {
    std::filesystem::create_directories(cfg_.frames_dir);
    // Whole frames from a camera of their own (the tracker's frame holds only its read-out region).
    samples_ = std::make_unique<SampleWriter>(SyntheticD415(std::move(mesh), cfg_.camera, camera_.T_H_C(), cfg_.seed + 2),
                                              0.30, 0.60);
  }
}

TrackerNode::~TrackerNode() = default;

void TrackerNode::flush_samples() {
  if (!samples_) return;
  samples_->flush();
  update_sample_counts();
}

std::string TrackerNode::sample_error() const { return samples_ ? samples_->last_error() : std::string(); }

void TrackerNode::update_sample_counts() {
  if (!samples_) return;
  counts_.frames_written = samples_->written();
  counts_.samples_skipped = samples_->skipped();
  counts_.samples_failed = samples_->failed();
}

std::optional<fglcm::object_pose_t> TrackerNode::on_frame(int64_t now_utime, const fglcm::sim_truth_t* truth,
                                                          double truth_age_ms, bool lockstep) {
  if (truth == nullptr) {
    ++counts_.truth_stale;
    last_error_ = "no simulator truth yet";
    return std::nullopt;
  }
  const double age_ms = lockstep ? static_cast<double>(now_utime - truth->utime) * 1e-3 : truth_age_ms;
  if (age_ms > cfg_.max_truth_age_ms || age_ms < -cfg_.max_truth_age_ms) {
    ++counts_.truth_stale;
    char buf[128];
    std::snprintf(buf, sizeof(buf), "simulator truth is %.1f ms old (limit %.1f ms)", age_ms, cfg_.max_truth_age_ms);
    last_error_ = buf;
    return std::nullopt;
  }
  std::string why;
  const auto conv = convert_truth(*truth, cfg_.object, camera_, &why);
  if (!conv) {
    ++counts_.truth_rejected;
    last_error_ = "truth rejected: " + why;
    return std::nullopt;
  }
  counts_.skipped_geoms += conv->skipped_geoms;
  const double c0 = thread_cpu_ms();
  const int64_t capture_utime = lockstep ? truth->utime : now_utime;
  camera_.capture(conv->scene, tracker_.requested_roi(capture_utime), frame_);
  frame_.seq = counts_.frames;
  frame_.capture_utime = capture_utime;
  last_result_ = tracker_.update(frame_);
  last_cpu_ms_ = thread_cpu_ms() - c0;
  last_scene_ = conv->scene;
  last_capture_utime_ = capture_utime;
  last_error_.clear();

  fglcm::object_pose_t pose{};
  // A frame whose registration was rejected while tracking repeats the last estimate: it carries the
  // capture time of the image that estimate came from, so a consumer that judges freshness by capture
  // time (the controller's liveness, the mode library's rest and velocity estimates) does not take a
  // frozen estimate for a new measurement.
  const bool coasting = last_result_.state == TrackState::kTracking && !last_result_.accepted &&
                        tracker_.estimate_capture_utime() > 0;
  if (coasting) ++counts_.coasted_frames;
  pose.capture_utime = coasting ? tracker_.estimate_capture_utime() : capture_utime;
  pose.utime = capture_utime + static_cast<int64_t>(cfg_.latency_ms * 1e3);
  pose.frame_seq = counts_.frames;
  const Eigen::Vector3d p = last_result_.pose_H.translation();
  const Eigen::Quaterniond q(last_result_.pose_H.linear());
  for (int i = 0; i < 3; ++i) pose.position[i] = p[i];
  pose.orientation[0] = q.w();
  pose.orientation[1] = q.x();
  pose.orientation[2] = q.y();
  pose.orientation[3] = q.z();
  pose.quality = std::clamp(last_result_.quality, 0.0, 1.0);
  pose.residual_mm = last_result_.residual_mm;
  pose.n_inliers = last_result_.n_inliers;
  pose.tracking_state = static_cast<int8_t>(last_result_.state);
  if (last_result_.state == TrackState::kLost || last_result_.state == TrackState::kReinit) ++counts_.lost_frames;
  if (last_result_.state == TrackState::kTracking && last_result_.accepted) {
    // Scoring only: how far a fresh estimate is from the truth it was rendered from. A repeated estimate
    // (coasting) is not scored again: against a newer truth it would count the motion since its own
    // capture as tracker error.
    const Eigen::Isometry3d& gt = conv->scene.object_pose_H;
    const double e_mm = 1000.0 * (last_result_.pose_H.translation() - gt.translation()).norm();
    const Eigen::AngleAxisd d(last_result_.pose_H.linear().transpose() * gt.linear());
    const double e_deg = std::abs(d.angle()) * 180.0 / M_PI;
    ++counts_.scored;
    counts_.sum_err_mm += e_mm;
    counts_.sum_err_deg += e_deg;
    counts_.max_err_mm = std::max(counts_.max_err_mm, e_mm);
    counts_.max_err_deg = std::max(counts_.max_err_deg, e_deg);
  }

  if (samples_ && counts_.frames % cfg_.frame_every == 0) {
    char name[64];
    std::snprintf(name, sizeof(name), "/frame_%06lld.png", static_cast<long long>(counts_.frames));
    samples_->offer(conv->scene, cfg_.frames_dir + name);  // rendered and written on the writer's thread
  }
  update_sample_counts();
  ++counts_.frames;
  return pose;
}

std::optional<fglcm::camera_preview_t> TrackerNode::make_preview() {
  if (!last_scene_) return std::nullopt;
  RgbdFrame small;
  preview_camera_.capture(*last_scene_, preview_camera_.intrinsics().full(), small);
  fglcm::camera_preview_t msg{};
  msg.utime = last_capture_utime_;
  msg.frame_seq = counts_.frames - 1;
  for (int y = 0; y < fglcm::camera_preview_t::HEIGHT; ++y) {
    for (int x = 0; x < fglcm::camera_preview_t::WIDTH; ++x) {
      const cv::Vec3b c = small.colour(y, x);
      msg.rgb[y][3 * x + 0] = static_cast<uint8_t>(c[2]);
      msg.rgb[y][3 * x + 1] = static_cast<uint8_t>(c[1]);
      msg.rgb[y][3 * x + 2] = static_cast<uint8_t>(c[0]);
      msg.depth_mm[y][x] = static_cast<int16_t>(std::min<int>(small.depth_mm(y, x), 32767));
    }
  }
  const Eigen::Vector3d p = last_result_.pose_H.translation();
  const Eigen::Quaterniond q(last_result_.pose_H.linear());
  for (int i = 0; i < 3; ++i) msg.est_position[i] = p[i];
  msg.est_orientation[0] = q.w();
  msg.est_orientation[1] = q.x();
  msg.est_orientation[2] = q.y();
  msg.est_orientation[3] = q.z();
  return msg;
}


std::optional<Eigen::Isometry3d> parse_start_prior(const std::string& start, const std::string& prior_position,
                                                   Eigen::Vector3d* position_out) {
  const std::vector<double> p = parse_numbers(prior_position, 3, "--prior-position x,y,z");
  const Eigen::Vector3d position(p[0], p[1], p[2]);
  if (position_out != nullptr) *position_out = position;
  if (start == "search") return std::nullopt;
  Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
  prior.translation() = position;
  prior.linear() = parse_orientation(start, "--start").toRotationMatrix();
  return prior;
}

}  // namespace fg::tracker_sim
