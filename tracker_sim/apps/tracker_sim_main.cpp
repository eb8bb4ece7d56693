// tracker_sim: the simulated RealSense D415 and 6D pose tracker.
//
// Subscribes SIM_TRUTH only to render the synthetic camera; estimates the object's pose from the rendered
// images alone and publishes OBJECT_POSE at 60 Hz (capture time = the rendered simulated time, publish time =
// capture + pipeline latency), CAMERA_PREVIEW at --preview-hz, HEALTH. Writes sample PNG frames (colour |
// depth) with --frames-dir. Runs in real time or as a lockstep participant (--clock sim).
//
// Logs, every 5 s and at exit, its counts and a score against the truth it rendered (scoring only).
// Exit codes: 0 stopped by a signal or the lockstep master's end, 2 bad flags or a missing/unusable mesh,
// 3 the bus could not be opened, 1 any other failure.
#include "fg/common/main_guard.hpp"
#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/health.hpp"
#include "fg/common/log.hpp"
#include "fg/common/realtime.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/common/shutdown.hpp"
#include "fg/tracker_sim/frame_pipeline.hpp"
#include "fg/tracker_sim/objects.hpp"
#include "fg/tracker_sim/tracker_node.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace fg;

// Health codes of tracker_sim (docs/ARCHITECTURE.md "Faults").
constexpr int32_t kCodeNoTruth = 1;       // no or stale simulator truth: no frames
constexpr int32_t kCodeTruthRejected = 2;  // truth could not be rendered (wrong object, off camera, bad values)
constexpr int32_t kCodeLost = 3;          // track lost, re-initialising
constexpr int32_t kCodeSearching = 4;     // initial search for the object

int do_main(int argc, char** argv) {
  log::set_process_name("tracker_sim");
  std::string lcm_url;
  std::string clock = "real";
  std::string asset_dir = FG_TRACKER_ASSET_DIR;
  std::string start = "A";
  std::string prior_position = "0,0,-0.13";
  double rate_hz = channels::kTrackerRateHz;
  double preview_hz = channels::kPreviewRateHz;
  tracker_sim::NodeConfig cfg;
  int64_t seed = 1;
  int rt_priority = 0;  // SCHED_FIFO priority of the frame loop with --clock real (0: normal scheduling)
  CLI::App app{"Synthetic D415 camera and render-and-compare 6D pose tracker"};
  app.add_option("--rt_priority", rt_priority, "SCHED_FIFO priority with --clock real (needs root; 0 = normal)")
      ->check(CLI::Range(0, 99));
  app.add_option("--lcm-url", lcm_url, "LCM URL (default $LCM_DEFAULT_URL or udpm ttl=0)");
  app.add_option("--clock", clock, "real | sim (lockstep participant)")->check(CLI::IsMember({"real", "sim"}));
  app.add_option("--object", cfg.object, "object name: cube, sphere, truck, duck, bunny");
  std::string colour_flag = "auto";
  app.add_option("--colour", colour_flag,
                 "photometric term: auto (on for the cube and the sphere, whose shapes are symmetric), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--seed", seed, "sensor-noise seed");
  app.add_option("--asset-dir", asset_dir, "directory of the simulator's generated object assets");
  app.add_option("--start", start,
                 "initial orientation prior: face A-F (cube convention; A = the scenes' placement) or w,x,y,z, "
                 "or 'search' for none (search SO(3)); a wrong prior is searched around, then globally");
  app.add_option("--prior-position", prior_position, "object position prior x,y,z in the hand frame, m");
  app.add_option("--rate", rate_hz, "camera frame rate, Hz")->check(CLI::Range(1.0, 120.0));
  app.add_option("--latency-ms", cfg.latency_ms, "camera-to-pose pipeline latency added to the capture time, ms")
      ->check(CLI::Range(0.0, 500.0));
  app.add_option("--max-truth-age-ms", cfg.max_truth_age_ms, "skip a frame when the newest truth is older, ms");
  app.add_option("--preview-hz", preview_hz, "CAMERA_PREVIEW rate, Hz (0 = off)")->check(CLI::Range(0.0, 30.0));
  app.add_option("--frames-dir", cfg.frames_dir, "write sample PNG frames (colour | depth) into this directory");
  app.add_option("--frame-every", cfg.frame_every, "one sample frame every this many camera frames (count)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--camera-distance", cfg.placement.distance_m, "camera distance from the object's nominal position, m");
  app.add_option("--camera-azimuth", cfg.placement.azimuth_deg, "camera azimuth about the hand's z axis from x, deg");
  app.add_option("--key-light", cfg.camera.key_light,
                 "strength of the room light the tracker does not model (0 = ring light only), fraction");
  app.add_option("--camera-elevation", cfg.placement.elevation_deg, "camera elevation, negative = below, deg");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  cfg.seed = static_cast<uint64_t>(seed);
  try {
    cfg.prior_pose_H = tracker_sim::parse_start_prior(start, prior_position, &cfg.prior_position_H);
    cfg.tracker.use_colour = tracker_sim::resolve_colour_flag(colour_flag, cfg.object);
  } catch (const std::exception& e) {
    FG_LOG_ERROR("bad flag: %s", e.what());
    return 2;
  }
  std::unique_ptr<tracker_sim::TrackerNode> node;
  try {
    node = std::make_unique<tracker_sim::TrackerNode>(tracker_sim::load_object(cfg.object, asset_dir), cfg);
  } catch (const std::exception& e) {
    FG_LOG_ERROR("%s", e.what());
    return 2;
  }
  if (clock == "real" && !apply_rt_priority_flag(rt_priority)) return 2;

  install_shutdown_handlers();
  std::unique_ptr<Bus> bus;
  try {
    bus = std::make_unique<Bus>(lcm_url);
  } catch (const BusError& e) {
    FG_LOG_ERROR("%s", e.what());
    return 3;
  }
  SafeSubscriber<fglcm::sim_truth_t> truth_sub(*bus, channels::kSimTruth);
  HealthReporter health(*bus, fglcm::health_t::PROC_TRACKER);
  TickSourceOptions to;
  to.mode = parse_clock_mode(clock);
  to.rate_hz = rate_hz;
  to.participant = fglcm::health_t::PROC_TRACKER;
  auto ticks = make_tick_source(*bus, to);
  FG_LOG_INFO("tracking '%s' at %.0f Hz, clock %s, latency %.1f ms, %s, %s, bus %s", cfg.object.c_str(), rate_hz,
              clock.c_str(), cfg.latency_ms, cfg.tracker.use_colour ? "depth and colour" : "depth only",
              cfg.prior_pose_H ? "known start" : "searching for the orientation",
              bus->url().c_str());

  const int preview_every = preview_hz > 0 ? std::max(1, static_cast<int>(std::lround(rate_hz / preview_hz))) : 0;
  TickSource::Tick tick;
  double cpu_sum = 0;
  int64_t cpu_n = 0;
  auto last_progress = std::chrono::steady_clock::now();
  // In lockstep the frames are processed on a worker, in order, while the simulation steps on: the tracker
  // answers a capture tick as soon as the frame is queued, and publishes each estimate before answering the
  // last tick before its publish time (capture + latency: 35 ms, so two frames may be in flight). Nobody
  // may use an estimate before its publish time, so the run stays deterministic; only wall time is saved.
  // Real time processes each frame inline.
  struct FrameOut {  // everything the main thread reports about a frame, taken on the worker
    std::optional<fglcm::object_pose_t> pose;
    std::optional<fglcm::camera_preview_t> preview;
    tracker_sim::TrackState state = tracker_sim::TrackState::kInitializing;
    double quality = 0.0;
    double cpu_ms = 0.0;
    tracker_sim::NodeCounts counts;
    std::string error;
  };
  const bool lockstep = ticks->lockstep();
  const std::size_t max_in_flight = lockstep ? tracker_sim::frames_in_flight(cfg.latency_ms, 1e3 / rate_hz) : 0;
  tracker_sim::FramePipeline<FrameOut> pipeline(lockstep);
  double blocked_s = 0.0;  // lockstep: wall time the main thread waited for the worker
  auto finish = [&]() {
    const auto t_wait = std::chrono::steady_clock::now();
    const FrameOut f = pipeline.pop();
    blocked_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wait).count();
    if (f.pose) {
      bus->publish(channels::kObjectPose, *f.pose);
      cpu_sum += f.cpu_ms;
      ++cpu_n;
      if (f.preview) bus->publish(channels::kCameraPreview, *f.preview);
    }
    const auto& c = f.counts;
    if (!f.pose) {
      health.set(fglcm::health_t::SEV_WARN, f.error.rfind("truth rejected", 0) == 0 ? kCodeTruthRejected : kCodeNoTruth,
                 f.error);
    } else if (f.state == tracker_sim::TrackState::kLost || f.state == tracker_sim::TrackState::kReinit) {
      health.set(fglcm::health_t::SEV_WARN, kCodeLost, "track lost, re-initialising");
    } else if (f.state == tracker_sim::TrackState::kInitializing) {
      health.set(fglcm::health_t::SEV_WARN, kCodeSearching, "searching for the object");
    } else {
      health.ok();
    }
    health.set_counts(truth_sub.accepted(), truth_sub.rejected() + c.truth_rejected, ticks->overruns());
    const auto now = std::chrono::steady_clock::now();
    if (now - last_progress >= std::chrono::seconds(5)) {
      last_progress = now;
      FG_LOG_INFO("frames=%lld state=%s quality=%.2f cpu_mean_ms=%.2f stale=%lld rejected=%lld lost_frames=%lld "
                  "coasted=%lld overruns=%lld score_mean_mm=%.2f score_mean_deg=%.2f",
                  static_cast<long long>(c.frames), tracker_sim::to_string(f.state), f.quality,
                  cpu_n > 0 ? cpu_sum / cpu_n : 0.0, static_cast<long long>(c.truth_stale),
                  static_cast<long long>(c.truth_rejected + truth_sub.rejected()),
                  static_cast<long long>(c.lost_frames), static_cast<long long>(c.coasted_frames),
                  static_cast<long long>(ticks->overruns()), c.scored > 0 ? c.sum_err_mm / c.scored : 0.0,
                  c.scored > 0 ? c.sum_err_deg / c.scored : 0.0);
    }
  };
  while (ticks->next(&tick)) {
    const double truth_age_ms =
        truth_sub.has_message()
            ? std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                        truth_sub.latest_receive_time())
                  .count()
            : 0.0;
    std::optional<fglcm::sim_truth_t> truth;
    if (truth_sub.has_message()) truth = truth_sub.latest();
    const int64_t utime = tick.utime;
    const bool want_preview = preview_every > 0 && tick.index % preview_every == 0;
    tracker_sim::TrackerNode* n = node.get();
    pipeline.submit([n, truth, truth_age_ms, utime, lockstep, want_preview]() {
      FrameOut f;
      f.pose = n->on_frame(utime, truth ? &*truth : nullptr, truth_age_ms, lockstep);
      if (f.pose && want_preview) f.preview = n->make_preview();
      f.state = n->state();
      f.quality = n->last_result().quality;
      f.cpu_ms = n->last_cpu_ms();
      f.counts = n->counts();
      f.error = n->last_error();
      return f;
    });
    while (pipeline.in_flight() > max_in_flight) finish();
    health.tick(tick.utime);
    ticks->done();
  }
  while (pipeline.in_flight() > 0) finish();
  node->flush_samples();
  if (node->counts().samples_failed > 0) {
    FG_LOG_WARN("%lld sample frame(s) could not be written; last: %s",
                static_cast<long long>(node->counts().samples_failed), node->sample_error().c_str());
  }
  const std::string reason = ticks->stop_reason();
  ticks->leave();
  const auto& c = node->counts();
  if (lockstep) {
    FG_LOG_INFO("lockstep: %zu frames in flight at most; waited %.3f s in all for frames still being processed "
                "(%.2f ms a frame)",
                max_in_flight, blocked_s, c.frames > 0 ? 1e3 * blocked_s / static_cast<double>(c.frames) : 0.0);
  }
  FG_LOG_INFO("stopped (%s): frames=%lld cpu_mean_ms=%.2f stale=%lld rejected=%lld lost_frames=%lld coasted=%lld "
              "overruns=%lld png=%lld png_skipped=%lld png_failed=%lld score: tracked=%lld mean_mm=%.2f mean_deg=%.2f "
              "max_mm=%.2f max_deg=%.2f",
              reason.empty() ? "signal" : reason.c_str(), static_cast<long long>(c.frames),
              cpu_n > 0 ? cpu_sum / cpu_n : 0.0, static_cast<long long>(c.truth_stale),
              static_cast<long long>(c.truth_rejected + truth_sub.rejected()), static_cast<long long>(c.lost_frames),
              static_cast<long long>(c.coasted_frames), static_cast<long long>(ticks->overruns()),
              static_cast<long long>(c.frames_written), static_cast<long long>(c.samples_skipped),
              static_cast<long long>(c.samples_failed), static_cast<long long>(c.scored),
              c.scored > 0 ? c.sum_err_mm / c.scored : 0.0, c.scored > 0 ? c.sum_err_deg / c.scored : 0.0,
              c.max_err_mm, c.max_err_deg);
  health.publish_now(ticks->now_utime());
  // The tracker has no job that can fail: a signal or the end of a lockstep run (master silent) is a
  // normal stop.
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("tracker_sim", do_main, argc, argv, 1); }
