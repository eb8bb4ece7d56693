// mode_characterize: drives each of the Model Q's safe modes from the canonical grasp in lockstep,
// in-process (simulated hand at 1 kHz, servo status at 200 Hz, the mode executor at 60 Hz, pose
// estimates from simulator truth through PoseEstimate with tracker-like noise and latency), measures
// every displacement from simulator truth, reproduces the paper's regrasp characterization (Fig. 7) and
// estimates rho. Writes steps.csv, fig7.csv, steps.png and fig7.png into --out; prints a table and ends
// with `yaw_deg=X roll_deg=Y ytrans_mm=Z ztrans_mm=W drops=N rho_est=R`.
// The table's "tilt" is the mean tilt from square after the steps (simulator truth; see
// tilt_from_square), a plainer figure of off-axis drift than the twist decomposition's "off-axis".
// Exit codes: 0 measured, 1 a drop or a failed step, 2 bad flags, 3 no model / output error.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/controller/scoring.hpp"
#include "fg/modes/characterize.hpp"
#include "fg/modes/gait_config_io.hpp"
#include "fg/modes/model_q_modes.hpp"
#include "fg/sim/hand_sim.hpp"
#include "fglcm/plan_t.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;

void print_table(const std::vector<fg::modes::ModeSummary>& rows, const char* title) {
  std::printf("\n%s\n", title);
  std::printf("%-16s %4s %5s %10s %9s %10s %12s %8s %8s\n", "step", "n", "fail", "mean", "spread", "mean|err|",
              "off-axis", "time_s", "tilt");
  for (const auto& s : rows) {
    const bool rot = s.mode == fg::modes::Mode::kRotZ || s.mode == fg::modes::Mode::kRotX;
    const double k = rot ? 1.0 / kDeg : 1e3;
    std::printf("%-16s %4d %5d %8.2f%s %7.2f%s %8.2f%s %8.2f%s %8.2f %6.1fd\n", s.label.c_str(), s.n, s.failures,
                s.mean * k, rot ? "d" : "mm", s.stddev * k, rot ? "d" : "mm", s.mean_abs_error * k, rot ? "d" : "mm",
                s.coupling * k, rot ? "deg" : "mm ", s.mean_duration, s.mean_tilt / kDeg);
  }
}

int do_main(int argc, char** argv) {
  CLI::App app{"Characterize the Model Q's safe modes in simulation (figures from simulator truth)"};
  fg::modes::CharacterizeOptions o;
  std::string out;  // default: runs/mode_characterize-<object>-s<seed> (runs/ is where every run's output goes)
  std::string suite = "characterize";
  bool no_noise = false, verbose = false;
  app.add_option("--object", o.object, "object: cube, sphere, truck, duck, bunny")->required();
  app.add_option("--seed", o.seed, "seed of the pose-estimate noise and the randomised runs")->required();
  app.add_option("--out", out, "output folder for steps.csv, fig7.csv, steps.png, fig7.png (default runs/mode_characterize-OBJECT-sSEED)");
  app.add_option("--suite", suite,
                 "characterize (per-mode steps + Fig. 7), steps, fig7, acceptance (adds the mixed sequence "
                 "and the randomised runs), sequence (--sequence's steps), or random (--runs sequences of "
                 "--random-steps random steps each)")
      ->check(CLI::IsMember({"characterize", "steps", "fig7", "acceptance", "sequence", "random"}));
  int random_steps = 6;
  app.add_option("--random-steps", random_steps, "steps per sequence in the random suite")->check(CLI::Range(1, 50));
  std::string sequence;
  app.add_option("--sequence", sequence,
                 "steps from the canonical grasp, comma-separated MODE:VALUE[xN] (yaw, roll in deg; y, z in mm; "
                 "xN repeats), e.g. yaw:+90x5,roll:-90,z:-5; implies --suite sequence");
  app.add_option("--runs", o.randomised_runs, "randomised runs in the acceptance suite, or sequences in the random suite")
      ->check(CLI::Range(0, 1000));
  app.add_option("--models-dir", o.models_dir, "models directory (default: the build tree's)");
  o.min_latency_frames = o.max_latency_frames = 3;
  app.add_option("--latency-frames", o.min_latency_frames,
                 "pose-estimate latency in 60 Hz frames (default 3: the stack's tracker, 35 ms after capture; "
                 "0: 1-2 frames at random, the unit tests' rig)")
      ->check(CLI::Range(0, 30));
  app.add_flag("--no-noise", no_noise, "pose estimate = truth with latency only (no noise)");
  app.add_flag("-v,--verbose", verbose, "print every step and the executor's decisions");
  app.add_flag("--randomise", o.randomise,
               "the sequence and random suites' runs with the object's mass and friction, the pads' and the "
               "tendons' friction varied as in the acceptance suite's randomised runs (seeded per run)");
  double frames_every = 0.0;
  int max_frames = 300;
  app.add_option("--frames-every", frames_every,
                 "pictures of the hand in motion: one every this many simulated seconds (0: none), captioned with "
                 "the step and the mode library's phase, into OUT/frames (hand_NNNN.png, hand_sheet.png)")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--max-frames", max_frames, "at most this many frames")->check(CLI::Range(1, 10000));
  std::string gait_file;
  app.add_option("--gait", gait_file, "JSON file of gait parameters (keys: GaitConfig field names) over the object's");
  CLI11_PARSE(app, argc, argv);
  o.max_latency_frames = o.min_latency_frames;
  if (!sequence.empty()) {
    if (app.count("--suite") > 0 && suite != "sequence") {
      std::fprintf(stderr, "mode_characterize: --sequence runs its own suite; drop --suite %s\n", suite.c_str());
      return 2;
    }
    suite = "sequence";
    std::string why;
    if (!fg::modes::parse_sequence(sequence, &o.sequence, &why)) {
      std::fprintf(stderr, "mode_characterize: --sequence: %s\n", why.c_str());
      return 2;
    }
  } else if (suite == "sequence") {
    std::fprintf(stderr, "mode_characterize: --suite sequence needs --sequence\n");
    return 2;
  }
  if (o.randomise && suite != "sequence" && suite != "random") {
    std::fprintf(stderr, "mode_characterize: --randomise is for the sequence and random suites (the acceptance "
                         "suite has its own randomised runs)\n");
    return 2;
  }
  if (out.empty()) out = "runs/mode_characterize-" + o.object + "-s" + std::to_string(o.seed);
  if (!fg::sim::is_object_name(o.object)) {
    std::fprintf(stderr, "mode_characterize: unknown object '%s'\n", o.object.c_str());
    return 2;
  }
  if (!gait_file.empty()) {
    try {
      o.gait = fg::modes::load_gait_overrides(gait_file, fg::modes::gait_for(o.object));
    } catch (const fg::ConfigError& e) {
      std::fprintf(stderr, "mode_characterize: %s\n", e.what());
      return 2;
    }
  }
  o.noise = !no_noise;
  o.trace = verbose;
  o.log = [verbose](const std::string& s) {
    if (verbose || s.rfind("block", 0) == 0 || s.rfind("fig7", 0) == 0) std::printf("%s\n", s.c_str());
    std::fflush(stdout);
  };
  if (!verbose) {
    o.log = [](const std::string& s) {
      if (s.rfind("  #", 0) != 0) std::printf("%s\n", s.c_str());
      std::fflush(stdout);
    };
  }

  // The output folder is made before the runs, so a folder it cannot write is said at once, not after
  // minutes of measuring.
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out, ec)) {
    std::fprintf(stderr, "mode_characterize: --out: cannot make the folder '%s'%s%s\n", out.c_str(),
                 ec ? ": " : "", ec ? ec.message().c_str() : "");
    return 3;
  }

  if (frames_every > 0.0) {
    fg::modes::FrameOptions fo;
    fo.dir = out + "/frames";
    fo.every_s = frames_every;
    fo.max_frames = max_frames;
    o.frames = std::make_shared<fg::modes::FrameRecorder>(fo);
  }

  fg::modes::CharacterizeResult r;
  try {
    fg::modes::RigConfig rc;
    rc.object = o.object;
    rc.models_dir = o.models_dir;
    rc.noise_enabled = o.noise;
    if (o.min_latency_frames > 0) rc.noise.min_latency_frames = rc.noise.max_latency_frames = o.min_latency_frames;
    r.pose_source = fg::modes::SimRig(rc).pose_source();
    std::printf("object=%s seed=%llu suite=%s%s%s pose_source: %s\n", o.object.c_str(),
                static_cast<unsigned long long>(o.seed), suite.c_str(), gait_file.empty() ? "" : " gait=",
                gait_file.c_str(), r.pose_source.c_str());
    if (suite == "characterize" || suite == "steps") fg::modes::run_steps_suite(o, &r);
    if (suite == "characterize" || suite == "fig7") fg::modes::run_fig7_suite(o, &r);
    if (suite == "acceptance") fg::modes::run_acceptance_suite(o, &r);
    if (suite == "sequence") fg::modes::run_sequence_suite(o, &r);
    if (suite == "random") fg::modes::run_random_suite(o, &r, random_steps);
  } catch (const fg::sim::SimError& e) {
    std::fprintf(stderr, "mode_characterize: %s\n", e.what());
    return 3;
  }

  if (suite != "sequence" && suite != "random") {
    print_table(fg::modes::summarize(r.steps, "steps"), "per-step displacement from the canonical grasp (truth)");
  }
  if (suite == "acceptance") {
    print_table(fg::modes::summarize(r.steps, "randomised"), "randomised runs (truth)");
  }
  if (suite == "sequence") print_table(fg::modes::summarize(r.steps, "sequence"), "the sequence's steps (truth)");
  if (suite == "random") {
    std::printf("\nrandom sequences: %d of %d steps, with a drop: %d, stopped with the object held: %d\n",
                r.random_sequences, random_steps, r.random_drops, r.random_failures);
  }
  std::printf("\ncumulative: yaw +%.1f / -%.1f deg, roll +%.1f / -%.1f deg, y +%.1f / -%.1f mm, z +%.1f / -%.1f mm\n",
              r.yaw_pos / kDeg, r.yaw_neg / kDeg, r.roll_pos / kDeg, r.roll_neg / kDeg, r.y_pos * 1e3, r.y_neg * 1e3,
              r.z_pos * 1e3, r.z_neg * 1e3);
  std::printf("time per 90 deg: yaw %.2f s, roll %.2f s (simulated)\n", r.yaw_s_per_90, r.roll_s_per_90);
  if (r.mixed_final_error >= 0.0) std::printf("mixed sequence final error: %.1f deg\n", r.mixed_final_error / kDeg);
  if (r.randomised_runs > 0) {
    std::printf("randomised runs: %d, with a drop: %d\n", r.randomised_runs, r.randomised_drops);
  }
  if (!r.fig7.empty()) {
    std::printf("fig7: rho_max=%.2f rad (largest start perturbation every transfer survived, worst axis), "
                "rho_est=%.2f rad (x 0.4, the paper's 0.2 / 0.5)\n", r.rho_max, r.rho_est);
    if (r.yaw_keep_band > 0.0) {
      std::printf("fig7: a 1-2 -> 3-4 hand-over keeps yaw errors up to %.2f rad and squares larger ones "
                  "(the minimum-energy pose)\n", r.yaw_keep_band);
    }
  }
  for (const auto& n : r.notes) std::printf("note: %s\n", n.c_str());
  if (suite == "acceptance") {
    std::printf("\nacceptance (issue 5's criteria, written for the cube; from simulator truth):\n");
    int met = 0, of_issue = 0, extra_short = 0;
    for (const auto& a : fg::modes::judge_acceptance(r)) {
      std::printf("  %-5s %s%s: %s\n", a.met ? "ok" : "short", a.of_issue ? "" : "(stricter, ours) ",
                  a.criterion.c_str(), a.figure.c_str());
      if (a.of_issue) {
        ++of_issue;
        met += a.met ? 1 : 0;
      } else {
        extra_short += a.met ? 0 : 1;
      }
    }
    std::printf("acceptance: %d of %d criteria met; %d stricter figure(s) short\n", met, of_issue, extra_short);
  }

  std::string why;
  bool wrote = true;
  wrote &= fg::modes::write_steps_csv(out + "/steps.csv", r.steps, &why);
  wrote &= fg::modes::plot_steps(out + "/steps.png", r.steps, "mode_characterize " + o.object + ": asked vs achieved (truth)", &why);
  if (!r.fig7.empty()) {
    wrote &= fg::modes::write_fig7_csv(out + "/fig7.csv", r.fig7, &why);
    wrote &= fg::modes::plot_fig7(out + "/fig7.png", r.fig7, "regrasp characterization (Fig. 7), " + o.object, &why);
  }
  if (wrote) {
    std::printf("wrote %s/steps.csv %s/steps.png%s\n", out.c_str(), out.c_str(),
                r.fig7.empty() ? "" : (" " + out + "/fig7.csv " + out + "/fig7.png").c_str());
  } else {
    std::fprintf(stderr, "mode_characterize: %s\n", why.c_str());
  }
  if (!r.trajectory.empty()) {
    // The sequence's run against time, as the stack's runs are plotted (scoring's trajectory table and
    // plot; build/bin/plot_trajectories reads the table too).
    fg::controller::Score sc;
    sc.samples.reserve(r.trajectory.size());
    for (const auto& p : r.trajectory) {
      fg::controller::TrajectorySample t;
      t.t = p.t;
      t.truth_r = p.truth_q;
      t.truth_t = p.truth_p;
      t.has_estimate = p.has_estimate;
      t.est_r = p.est_q;
      t.est_t = p.est_p;
      static_assert(static_cast<int>(fg::modes::Mode::kRotZ) == fglcm::plan_t::MODE_ROT_Z &&
                        static_cast<int>(fg::modes::Mode::kRotX) == fglcm::plan_t::MODE_ROT_X &&
                        static_cast<int>(fg::modes::Mode::kTransY) == fglcm::plan_t::MODE_TRANS_Y &&
                        static_cast<int>(fg::modes::Mode::kTransZ) == fglcm::plan_t::MODE_TRANS_Z,
                    "Mode's values are plan_t's MODE_*");
      t.mode = static_cast<int8_t>(p.mode);
      sc.samples.push_back(t);
    }
    const bool ok = fg::controller::write_trajectory_csv(sc, out + "/trajectory.csv") &&
                    fg::controller::plot_trajectory(sc, out + "/trajectory.png",
                                                    "mode_characterize " + o.object + ": " + sequence +
                                                        " (truth solid, estimate dotted)");
    if (ok) {
      std::printf("wrote %s/trajectory.csv %s/trajectory.png\n", out.c_str(), out.c_str());
    } else {
      std::fprintf(stderr, "mode_characterize: cannot write %s/trajectory.csv or .png\n", out.c_str());
    }
    wrote &= ok;
  }
  if (o.frames) {
    // Frames asked for and none made (no GL context, an unwritable folder) is an output not written.
    std::string fwhy;
    const bool sheet = o.frames->write_sheet(&fwhy);
    if (sheet) {
      std::printf("wrote %d frames %s/hand_NNNN.png and %s/hand_sheet.png%s\n", o.frames->written(),
                  o.frames->options().dir.c_str(), o.frames->options().dir.c_str(),
                  o.frames->skipped() > 0 ? (" (" + std::to_string(o.frames->skipped()) + " more past --max-frames)").c_str() : "");
    }
    if (!o.frames->error().empty()) {
      std::fprintf(stderr, "mode_characterize: frames stopped after %d: %s\n", o.frames->written(), o.frames->error().c_str());
    } else if (!sheet) {
      std::fprintf(stderr, "mode_characterize: frames: %s\n", fwhy.c_str());
    }
    wrote &= sheet && o.frames->error().empty();
  }
  const double yaw = std::min(r.yaw_pos, r.yaw_neg) / kDeg, roll = std::min(r.roll_pos, r.roll_neg) / kDeg;
  const double ytr = std::min(r.y_pos, r.y_neg) * 1e3, ztr = std::min(r.z_pos, r.z_neg) * 1e3;
  std::printf("yaw_deg=%.1f roll_deg=%.1f ytrans_mm=%.1f ztrans_mm=%.1f drops=%d rho_est=%.2f\n", yaw, roll, ytr, ztr,
              r.drops, r.rho_est);
  if (!wrote) return 3;
  return (r.drops > 0 || r.failures > 0) ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("mode_characterize", do_main, argc, argv, 3); }
