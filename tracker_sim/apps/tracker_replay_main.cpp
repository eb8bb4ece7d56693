// tracker_replay: runs the tracker again on the scenes of a recorded stack run. It reads SIM_TRUTH from a
// run's LCM log (launch.sh writes <out>/run.lcmlog), renders the synthetic D415 from it every camera
// frame, tracks the object from those images alone (as tracker_sim did, through the same TrackerNode) and
// scores the estimates against the truth they were rendered from. tracker_eval's scripted motion has the
// fingers near the object but never touching it; here the fingers grip it as the modes do, so this is the
// figure for the tracker in the stack, and tracker flags can be changed to see what they do to it.
//
// It also scores the live tracker's OBJECT_POSE of the same log (matched to the truth sample rendered for
// it by capture time), so the replay can be checked against what the stack saw.
//
// Last line, exactly:
//   frames=N tracked=M mean_deg=A p95_deg=B max_deg=C mean_mm=D p95_mm=E lost=L live_mean_deg=F live_max_deg=G
// Exit code: 0 ran, 2 bad flags or unusable mesh, 3 unreadable log, no SIM_TRUTH in it or none that could be
// rendered (another object's, say: the figures line is still printed).
#include "fg/common/main_guard.hpp"
#include "figures.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/health.hpp"
#include "fg/common/log_event.hpp"
#include "fg/tracker_sim/objects.hpp"
#include "fg/tracker_sim/tracker_node.hpp"
#include "fg/tracker_sim/truth_input.hpp"
#include "fglcm/object_pose_t.hpp"
#include "fglcm/sim_truth_t.hpp"

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using fg::tracker_sim::figures::max_of;
using fg::tracker_sim::figures::mean;
using fg::tracker_sim::figures::percentile;

// The estimate's rotation error as a rotation vector in the hand frame (R_est R_true^T), deg: which axis
// the error is about (a yaw bias shows in z).
Eigen::Vector3d rotation_error_H_deg(const Eigen::Matrix3d& R_est, const Eigen::Matrix3d& R_true) {
  const Eigen::AngleAxisd aa(R_est * R_true.transpose());
  return aa.axis() * aa.angle() * 180.0 / M_PI;
}

double angle_deg(const Eigen::Matrix3d& R_est, const Eigen::Matrix3d& R_true) {
  return std::abs(Eigen::AngleAxisd(R_est.transpose() * R_true).angle()) * 180.0 / M_PI;
}

// The entry of `by_time` nearest `t` within `tol` (us), or nullptr: a live estimate and the truth sample it
// was captured at share a time in lockstep; in real time they are a few ms apart.
constexpr int64_t kMatchUs = 3000;  // a live estimate and a truth sample within this are the same instant

const Eigen::Matrix3d* nearest(const std::map<int64_t, Eigen::Matrix3d>& by_time, int64_t t, int64_t tol) {
  const Eigen::Matrix3d* best = nullptr;
  int64_t best_d = tol + 1;
  for (auto it = by_time.lower_bound(t - tol); it != by_time.end() && it->first <= t + tol; ++it) {
    const int64_t d = std::llabs(it->first - t);
    if (d < best_d) {
      best_d = d;
      best = &it->second;
    }
  }
  return best;
}

int do_main(int argc, char** argv) {
  CLI::App app{"Run the pose tracker again on the scenes of a recorded stack run (its run.lcmlog) and score it"};
  std::string log_path;
  std::string object;
  std::string asset_dir = FG_TRACKER_ASSET_DIR;
  std::string start = "A";
  std::string prior_position = "0,0,-0.13";
  std::string csv_path;
  int64_t seed = 1;
  double rate_hz = fg::channels::kTrackerRateHz;
  fg::tracker_sim::NodeConfig cfg;
  double occlusion_gate_mm = cfg.tracker.occlusion_gate_m * 1e3;
  std::string colour_flag = "auto";
  app.add_option("--log", log_path, "LCM log of a stack run (launch.sh's <out>/run.lcmlog)")->required();
  app.add_option("--object", object, "object name (default: the one named in the log's SIM_TRUTH)");
  app.add_option("--asset-dir", asset_dir, "directory of the simulator's generated object assets");
  app.add_option("--start", start, "initial orientation prior, as tracker_sim's --start (A-F, w,x,y,z or 'search')");
  app.add_option("--prior-position", prior_position, "object position prior x,y,z in the hand frame, m");
  app.add_option("--seed", seed, "sensor-noise seed");
  app.add_option("--rate", rate_hz, "camera frame rate, Hz")->check(CLI::Range(1.0, 120.0));
  app.add_option("--camera-distance", cfg.placement.distance_m,
                 "camera distance from the object's nominal position, m");
  app.add_option("--camera-azimuth", cfg.placement.azimuth_deg, "camera azimuth about the hand's z axis from x, deg");
  app.add_option("--camera-elevation", cfg.placement.elevation_deg, "camera elevation, negative = below, deg");
  app.add_option("--key-light", cfg.camera.key_light,
                 "strength of the room light the tracker does not model, fraction");
  app.add_option("--occlusion-gate-mm", occlusion_gate_mm,
                 "tracker: observed this much in front of the model counts as an occluder, mm")
      ->check(CLI::Range(0.5, 50.0));
  app.add_option("--iterations", cfg.tracker.iterations, "tracker: Gauss-Newton iterations per frame")
      ->check(CLI::Range(1, 100));
  app.add_option("--colour", colour_flag,
                 "tracker: photometric term auto (as tracker_sim: on for the cube and the sphere), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--csv", csv_path,
                 "write one line per camera frame: time, state, quality, errors and the rotation error's hand axes");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  cfg.seed = static_cast<uint64_t>(seed);
  cfg.tracker.occlusion_gate_m = occlusion_gate_mm * 1e-3;
  cfg.max_truth_age_ms = 1e9;  // replayed: the truth is the tick's own
  try {
    cfg.prior_pose_H = fg::tracker_sim::parse_start_prior(start, prior_position, &cfg.prior_position_H);
  } catch (const std::exception& e) {
    std::cerr << "tracker_replay: bad flag: " << e.what() << "\n";
    return 2;
  }

  lcm::LogFile log(log_path, "r");
  if (!log.good()) {
    std::cerr << "tracker_replay: cannot read LCM log '" << log_path << "'\n";
    return 3;
  }
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    if (!csv) {
      std::cerr << "tracker_replay: cannot write '" << csv_path << "'\n";
      return 2;
    }
    csv << "t_s,state,quality,err_deg,err_mm,err_about_x_deg,err_about_y_deg,err_about_z_deg,live_err_deg\n";
  }

  std::unique_ptr<fg::tracker_sim::TrackerNode> node;
  const auto period_us = static_cast<int64_t>(std::llround(1e6 / rate_hz));
  int64_t next_tick = std::numeric_limits<int64_t>::min();
  int64_t first_utime = -1;
  int64_t skipped = 0, rejected = 0;
  std::string last_reject;
  std::vector<double> err_deg, err_mm, live_deg;
  // Truth orientations by time, to score the live OBJECT_POSE estimates (capture time = the truth's time in
  // lockstep; in real time the nearest sample within 3 ms).
  std::map<int64_t, Eigen::Matrix3d> truth_R;
  int64_t lost = 0, last_utime = 0;
  // The live estimates by capture time, read first so that the per-frame lines can show them.
  std::map<int64_t, Eigen::Matrix3d> live_at;
  {
    lcm::LogFile first_pass(log_path, "r");
    for (const lcm::LogEvent* e = first_pass.readNextEvent(); e != nullptr; e = first_pass.readNextEvent()) {
      if (e->channel != fg::channels::kObjectPose) continue;
      fglcm::object_pose_t p;
      std::string why;
      if (!fg::decode_valid(*e, &p, &why)) {
        ++skipped;  // malformed: counted, not fatal
        continue;
      }
      // Scored as tracker_sim scores itself: fresh estimates while tracking (a repeated one, coasting, has
      // an earlier estimate's capture time and is already in).
      if (p.tracking_state != fglcm::object_pose_t::STATE_TRACKING || live_at.count(p.capture_utime) > 0) continue;
      const Eigen::Quaterniond q(p.orientation[0], p.orientation[1], p.orientation[2], p.orientation[3]);
      live_at[p.capture_utime] = q.normalized().toRotationMatrix();
    }
  }
  for (const lcm::LogEvent* e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
    if (e->channel != fg::channels::kSimTruth) continue;
    fglcm::sim_truth_t t;
    std::string why;
    if (!fg::decode_valid(*e, &t, &why)) {
      ++skipped;  // malformed: counted, not fatal
      continue;
    }
    if (!node) {
      if (object.empty()) object = fg::get_text(t.object_name);
      cfg.object = object;
      try {
        cfg.tracker.use_colour = fg::tracker_sim::resolve_colour_flag(colour_flag, object);
      } catch (const std::exception& ex) {
        std::cerr << "tracker_replay: bad flag: " << ex.what() << "\n";
        return 2;
      }
      try {
        node = std::make_unique<fg::tracker_sim::TrackerNode>(fg::tracker_sim::load_object(object, asset_dir), cfg);
      } catch (const std::exception& ex) {
        std::cerr << "tracker_replay: " << ex.what() << "\n";
        return 2;
      }
      first_utime = t.utime;
      next_tick = t.utime;
    }
    {
      const Eigen::Quaterniond q(t.object_orientation[0], t.object_orientation[1], t.object_orientation[2],
                                 t.object_orientation[3]);
      truth_R[t.utime] = q.normalized().toRotationMatrix();
    }
    last_utime = t.utime;
    if (t.utime < next_tick) continue;
    while (next_tick <= t.utime) next_tick += period_us;
    if (!node->on_frame(t.utime, &t, 0.0, /*lockstep=*/true)) {
      if (++rejected <= 5) {
        std::cerr << "tracker_replay: frame at " << (t.utime - first_utime) * 1e-6 << " s: " << node->last_error()
                  << (rejected == 5 ? " (further rejections only counted)" : "") << "\n";
      }
      last_reject = node->last_error();
      continue;
    }
    const auto& r = node->last_result();
    const auto& scene = node->last_scene();
    if (!scene) continue;
    const Eigen::Isometry3d& gt = scene->object_pose_H;
    const bool fresh = r.state == fg::tracker_sim::TrackState::kTracking && r.accepted;
    const double e_deg = angle_deg(r.pose_H.linear(), gt.linear());
    const double e_mm = 1000.0 * (r.pose_H.translation() - gt.translation()).norm();
    if (fresh) {
      err_deg.push_back(e_deg);
      err_mm.push_back(e_mm);
    }
    if (r.state == fg::tracker_sim::TrackState::kLost || r.state == fg::tracker_sim::TrackState::kReinit) ++lost;
    if (csv) {
      const Eigen::Vector3d axis = rotation_error_H_deg(r.pose_H.linear(), gt.linear());
      char line[256];
      std::snprintf(line, sizeof(line), "%.4f,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,", (t.utime - first_utime) * 1e-6,
                    fg::tracker_sim::to_string(r.state), r.quality, e_deg, e_mm, axis.x(), axis.y(), axis.z());
      csv << line;
      // The live estimate captured nearest this truth sample, within half a frame (in real time the live
      // frames are not the replay's), against this truth.
      if (const Eigen::Matrix3d* live = nearest(live_at, t.utime, period_us / 2)) csv << angle_deg(*live, gt.linear());
      csv << "\n";
    }
  }
  if (!node) {
    std::cerr << "tracker_replay: no SIM_TRUTH sample in '" << log_path << "'\n";
    return 3;
  }
  // The live estimates against the truth sample they were captured at (the nearest within 3 ms).
  for (const auto& [capture, R] : live_at) {
    if (const Eigen::Matrix3d* truth = nearest(truth_R, capture, kMatchUs)) live_deg.push_back(angle_deg(R, *truth));
  }
  if (skipped > 0) std::cerr << "tracker_replay: " << skipped << " malformed message(s) skipped\n";
  const auto& c = node->counts();
  std::printf("object=%s log_span_s=%.1f rejected=%lld coasted=%lld live_scored=%zu\n", object.c_str(),
              (last_utime - first_utime) * 1e-6, static_cast<long long>(rejected),
              static_cast<long long>(c.coasted_frames), live_deg.size());
  std::printf("frames=%lld tracked=%zu mean_deg=%.3f p95_deg=%.3f max_deg=%.3f mean_mm=%.3f p95_mm=%.3f lost=%lld "
              "live_mean_deg=%.3f live_max_deg=%.3f\n",
              static_cast<long long>(c.frames), err_deg.size(), mean(err_deg), percentile(err_deg, 0.95),
              max_of(err_deg), mean(err_mm), percentile(err_mm, 0.95), static_cast<long long>(lost), mean(live_deg),
              max_of(live_deg));
  std::fflush(stdout);
  if (c.frames == 0) {
    std::cerr << "tracker_replay: no frame of '" << log_path << "' could be rendered: " << last_reject << "\n";
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("tracker_replay", do_main, argc, argv, 1); }
