// tracker_eval: runs the synthetic D415 and the pose tracker against a scripted ground-truth motion (the object
// turning about every axis with fingers occluding it) and prints the error and CPU figures. The tracker runs
// from its own previous estimates; truth only feeds the renderer and the scoring. Last line, exactly:
//   median_mm=A median_deg=B p95_mm=C p95_deg=D mean_ms=E lost=F
// Times are CPU time of the one thread doing render + estimate (mean_ms), wall time printed alongside.
// Exit code: 0 ran (figures printed), 2 bad flags or unusable mesh.
#include "fg/common/main_guard.hpp"
#include "figures.hpp"
#include "fg/tracker_sim/eval_scene.hpp"
#include "fg/tracker_sim/objects.hpp"
#include "fg/tracker_sim/synthetic_camera.hpp"
#include "fg/tracker_sim/tracker.hpp"

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <random>
#include <ctime>
#include <vector>

namespace {

using fg::tracker_sim::TrackState;

// CPU time of this thread, ms: the per-frame cost on one core, unaffected by other processes sharing it.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

using fg::tracker_sim::figures::mean;
using fg::tracker_sim::figures::percentile;

// Draws the estimated pose's axes (x red, y green, z blue, 3 cm) on a colour image.
void draw_axes(cv::Mat3b& img, const fg::tracker_sim::PinholeCamera& cam, const Eigen::Isometry3d& T_C_O) {
  auto px = [&](const Eigen::Vector3d& p_O) {
    const Eigen::Vector3d p = T_C_O * p_O;
    return cv::Point(static_cast<int>(cam.fx * p.x() / p.z() + cam.cx), static_cast<int>(cam.fy * p.y() / p.z() + cam.cy));
  };
  const cv::Point o = px(Eigen::Vector3d::Zero());
  cv::line(img, o, px(Eigen::Vector3d(0.03, 0, 0)), cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
  cv::line(img, o, px(Eigen::Vector3d(0, 0.03, 0)), cv::Scalar(0, 255, 0), 2, cv::LINE_AA);
  cv::line(img, o, px(Eigen::Vector3d(0, 0, 0.03)), cv::Scalar(255, 0, 0), 2, cv::LINE_AA);
}

int do_main(int argc, char** argv) {
  CLI::App app{"Evaluate the synthetic-camera pose tracker against scripted ground truth"};
  std::string object = "cube";
  int frames = 2000;
  uint64_t seed = 1;
  std::string asset_dir = FG_TRACKER_ASSET_DIR;
  bool builtin = false;
  std::string frames_dir;
  int frame_every = 200;
  int inject_bad_every = 0;
  double distance = 0.40;
  double azimuth = 35.0;
  double elevation = -30.0;
  bool verbose = false;
  bool unknown_orientation = false;
  std::string colour_flag = "auto";
  app.add_option("--object", object, "object name: cube, sphere, truck, duck, bunny");
  app.add_option("--frames", frames, "number of camera frames at 60 Hz (count)")->check(CLI::Range(1, 10000000));
  app.add_option("--seed", seed, "random seed of the motion, initial error and sensor noise");
  app.add_option("--asset-dir", asset_dir, "directory of the simulator's generated object assets (make_assets)");
  app.add_flag("--builtin-objects", builtin,
               "use the built-in procedural cube/sphere and packaged truck/duck instead of the simulator's assets");
  app.add_option("--write-frames", frames_dir, "write sample frames (colour | depth PNG) into this directory");
  app.add_option("--frame-every", frame_every, "write one sample frame every this many frames (count)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--inject-bad-every", inject_bad_every,
                 "feed a bad truth (NaN / off-camera pose) every this many frames; 0 = never (count)");
  app.add_option("--camera-distance", distance, "camera distance from the object's nominal position (m)");
  app.add_option("--camera-azimuth", azimuth, "camera azimuth about the hand's z axis from x (deg)");
  app.add_option("--camera-elevation", elevation, "camera elevation, negative = below the object (deg)");
  app.add_flag("--verbose", verbose, "print one line per frame");
  double segment_s = 10.0;
  app.add_option("--segment-s", segment_s, "seconds per full turn of the scripted motion (10 = 36 deg/s; 0.5 = 720 deg/s, a swing)")
      ->check(CLI::Range(0.1, 1000.0));
  int drop_every = 0, drop_frames = 0;
  app.add_option("--drop-every", drop_every,
                 "drop frames every this many frames, as a stalled machine or camera does; 0 = never (count)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--drop-frames", drop_frames, "frames dropped each time (count)")->check(CLI::Range(0, 1000));
  app.add_flag("--unknown-orientation", unknown_orientation,
               "start from a position prior only (search SO(3)) instead of a pose 3 mm / 5 deg off");
  app.add_option("--colour", colour_flag,
                 "photometric term: auto (as tracker_sim: on for the cube and the sphere), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  fg::tracker_sim::ObjectMesh mesh;
  try {
    mesh = fg::tracker_sim::load_object(object, builtin ? std::string() : asset_dir);
  } catch (const std::exception& e) {
    std::cerr << "tracker_eval: " << e.what() << "\n";
    return 2;
  }
  fg::tracker_sim::CameraPlacement placement;
  placement.distance_m = distance;
  placement.azimuth_deg = azimuth;
  placement.elevation_deg = elevation;
  Eigen::Isometry3d T_H_C;
  try {
    T_H_C = fg::tracker_sim::camera_pose_in_hand(placement);
  } catch (const std::exception& e) {
    std::cerr << "tracker_eval: " << e.what() << "\n";
    return 2;
  }
  fg::tracker_sim::D415Config cam_cfg;
  fg::tracker_sim::SyntheticD415 camera(mesh, cam_cfg, T_H_C, seed);
  fg::tracker_sim::SyntheticD415 preview_camera(mesh, cam_cfg, T_H_C, seed + 7777);
  fg::tracker_sim::TrackerConfig tracker_cfg;
  tracker_cfg.use_colour = fg::tracker_sim::resolve_colour_flag(colour_flag, object);
  fg::tracker_sim::PoseTracker tracker(mesh, camera.intrinsics(), T_H_C, tracker_cfg);
  fg::tracker_sim::MotionConfig motion_cfg;
  motion_cfg.segment_s = segment_s;
  fg::tracker_sim::ScriptedMotion motion(seed, mesh.bounding_radius(), motion_cfg);
  if (!frames_dir.empty()) std::filesystem::create_directories(frames_dir);

  // Prior: the nominal grasp, i.e. the first true pose disturbed by a few mm and degrees (the tracker must
  // lock on by itself).
  std::mt19937_64 gen(seed + 99);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::Isometry3d prior = motion.at(0).object_pose_H;
  prior.translation() += 0.003 * Eigen::Vector3d(nd(gen), nd(gen), nd(gen)).normalized();
  prior.linear() = Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d(nd(gen), nd(gen), nd(gen)).normalized())
                       .toRotationMatrix() *
                   prior.linear();
  if (unknown_orientation) {
    tracker.initialize_search(prior.translation());
  } else {
    tracker.initialize(prior);
  }

  std::vector<double> err_mm;
  std::vector<double> err_deg;
  std::vector<double> cpu_ms;
  std::vector<double> render_ms;
  std::vector<double> wall_ms;
  int64_t lost_frames = 0;
  int64_t loss_events = 0;
  int64_t init_frames = 0;
  int64_t rejected = 0;
  int64_t occluded_samples = 0;
  int64_t total_samples = 0;
  bool locked = false;
  TrackState prev = TrackState::kInitializing;
  fg::tracker_sim::RgbdFrame frame;
  using clock = std::chrono::steady_clock;
  // After each drop: the error of the first frame and the largest of the first five (tracked frames).
  int64_t drops = 0;
  int since_drop = -1;
  std::vector<double> after_drop_deg, after_drop_mm;
  double after_drop_max_deg = 0.0, after_drop_max_mm = 0.0;
  for (int k = 0; k < frames; ++k) {
    if (drop_every > 0 && drop_frames > 0 && k > 0 && k % drop_every == 0) {
      k += drop_frames;  // not captured
      ++drops;
      since_drop = 0;
      if (k >= frames) break;
    }
    fg::tracker_sim::SceneTruth truth = motion.at(k);
    if (inject_bad_every > 0 && k > 0 && k % inject_bad_every == 0) {
      // Alternate a NaN pose and a pose far off camera: both must be rejected and counted, the track kept.
      fg::tracker_sim::SceneTruth bad = truth;
      if ((k / inject_bad_every) % 2 == 0) {
        bad.object_pose_H.translation().x() = std::numeric_limits<double>::quiet_NaN();
      } else {
        bad.object_pose_H.translation() = T_H_C * Eigen::Vector3d(0, 0, -1.0);
      }
      if (const auto why = fg::tracker_sim::check_scene(bad, camera)) {
        ++rejected;
        std::cerr << "tracker_eval: frame " << k << " truth rejected: " << *why << "\n";
      }
    }
    if (const auto why = fg::tracker_sim::check_scene(truth, camera)) {
      ++rejected;
      std::cerr << "tracker_eval: frame " << k << " truth rejected: " << *why << "\n";
      continue;
    }
    const auto t0 = clock::now();
    const double c0 = thread_cpu_ms();
    // Frames carry their capture time (60 Hz), as the tracker process's do.
    const int64_t capture_utime = 1000000 + static_cast<int64_t>(std::llround(k * 1e6 / 60.0));
    camera.capture(truth, tracker.requested_roi(capture_utime), frame);
    frame.capture_utime = capture_utime;
    const double c1 = thread_cpu_ms();
    const fg::tracker_sim::TrackResult r = tracker.update(frame);
    const double c2 = thread_cpu_ms();
    const auto t2 = clock::now();
    const double ms_render = c1 - c0;
    const double ms_total = c2 - c0;
    if (r.state == TrackState::kTracking) locked = true;
    if (!locked) {
      ++init_frames;
    } else {
      cpu_ms.push_back(ms_total);
      render_ms.push_back(ms_render);
      wall_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
      if (r.state != TrackState::kTracking) ++lost_frames;
      if (r.state == TrackState::kLost && prev != TrackState::kLost) ++loss_events;
      const Eigen::Isometry3d& gt = truth.object_pose_H;
      err_mm.push_back(1000.0 * (r.pose_H.translation() - gt.translation()).norm());
      const Eigen::Matrix3d dR = r.pose_H.linear().transpose() * gt.linear();
      err_deg.push_back(std::acos(std::clamp((dR.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI);
      occluded_samples += r.n_occluded;
      total_samples += r.n_samples;
      if (since_drop >= 0) {
        if (since_drop == 0) {
          after_drop_deg.push_back(err_deg.back());
          after_drop_mm.push_back(err_mm.back());
        }
        after_drop_max_deg = std::max(after_drop_max_deg, err_deg.back());
        after_drop_max_mm = std::max(after_drop_max_mm, err_mm.back());
        if (++since_drop >= 5) since_drop = -1;
      }
    }
    prev = r.state;
    if (verbose) {
      std::printf("frame=%d state=%s err_mm=%.3f err_deg=%.3f q=%.3f smp=%d inl=%d occ=%d ncc=%.2f res_mm=%.2f ms=%.3f\n", k,
                  fg::tracker_sim::to_string(r.state), err_mm.empty() ? -1.0 : err_mm.back(),
                  err_deg.empty() ? -1.0 : err_deg.back(), r.quality, r.n_samples, r.n_inliers, r.n_occluded, r.colour_ncc,
                  r.residual_mm, ms_total);
    }
    if (!frames_dir.empty() && k % frame_every == 0) {
      fg::tracker_sim::RgbdFrame full;
      preview_camera.capture(truth, preview_camera.intrinsics().full(), full);
      cv::Mat3b colour = full.colour.clone();
      draw_axes(colour, camera.intrinsics(), T_H_C.inverse() * r.pose_H);
      fg::tracker_sim::RgbdFrame annotated = full;
      annotated.colour = colour;
      char name[256];
      std::snprintf(name, sizeof(name), "%s/%s_%06d.png", frames_dir.c_str(), object.c_str(), k);
      // And a 3x zoom around the object, where the tracker works.
      const cv::Rect zoom = fg::tracker_sim::sphere_roi(camera.intrinsics(), T_H_C.inverse() * truth.object_pose_H.translation(),
                                                        1.6 * mesh.bounding_radius(), 4);
      char zname[256];
      std::snprintf(zname, sizeof(zname), "%s/%s_%06d_zoom.png", frames_dir.c_str(), object.c_str(), k);
      try {
        fg::tracker_sim::write_frame_png(name, annotated, 0.30, 0.55);
        if (zoom.area() > 0) {
          fg::tracker_sim::RgbdFrame crop;
          crop.colour = annotated.colour(zoom).clone();
          crop.depth_mm = annotated.depth_mm(zoom).clone();
          cv::resize(crop.colour, crop.colour, cv::Size(), 3, 3, cv::INTER_NEAREST);
          cv::resize(crop.depth_mm, crop.depth_mm, cv::Size(), 3, 3, cv::INTER_NEAREST);
          fg::tracker_sim::write_frame_png(zname, crop, 0.33, 0.47);
        }
      } catch (const std::exception& e) {
        std::cerr << "tracker_eval: " << e.what() << "\n";
      }
    }
  }
  const double occ_pct = total_samples > 0 ? 100.0 * static_cast<double>(occluded_samples) / total_samples : 0.0;
  std::printf("object=%s frames=%d seed=%llu init_frames=%lld loss_events=%lld rejected=%lld occluded_pct=%.1f "
              "render_mean_ms=%.3f cpu_p95_ms=%.3f wall_mean_ms=%.3f mesh_triangles=%zu\n",
              object.c_str(), frames, static_cast<unsigned long long>(seed), static_cast<long long>(init_frames),
              static_cast<long long>(loss_events), static_cast<long long>(rejected), occ_pct, mean(render_ms),
              percentile(cpu_ms, 0.95), mean(wall_ms), mesh.triangles.size());
  if (drops > 0) {
    std::printf("drops=%lld dropped_frames=%d after_drop_mean_deg=%.3f after_drop_mean_mm=%.3f after_drop_max_deg=%.3f "
                "after_drop_max_mm=%.3f (first frame after a drop; max over its first five)\n",
                static_cast<long long>(drops), drop_frames, mean(after_drop_deg), mean(after_drop_mm),
                after_drop_max_deg, after_drop_max_mm);
  }
  std::printf("median_mm=%.3f median_deg=%.3f p95_mm=%.3f p95_deg=%.3f mean_ms=%.3f lost=%lld\n",
              percentile(err_mm, 0.5), percentile(err_deg, 0.5), percentile(err_mm, 0.95), percentile(err_deg, 0.95),
              mean(cpu_ms), static_cast<long long>(locked ? lost_frames : frames));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("tracker_eval", do_main, argc, argv, 1); }
