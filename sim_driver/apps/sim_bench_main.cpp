// sim_bench: holds an object in the simulated Model Q with its canonical grasp and steps the physics as
// the driver does (servo models every 1 ms step, goals refreshed at 200 Hz), on one core, timing it.
// Prints the figures and, as the last line, `rtf=X` (simulated seconds per wall-clock second).
// With --holds it first runs the 10 s hold trials of every hold that suits the object (the figures the
// tests check: slip at the holding pads, object displacement and rotation).
// Exit codes: 0 measured, 1 the object was dropped or the simulation diverged, 2 bad flags, 3 no model.
#include <chrono>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/sim/grasp.hpp"
#include "fg/sim/hand_sim.hpp"

namespace {

int do_main(int argc, char** argv) {
  CLI::App app{"Real-time factor of the simulated Model Q holding an object"};
  fg::sim::SimConfig config;
  double seconds = 20.0;
  bool holds = false;
  app.add_option("--object", config.object, "object: cube, sphere, truck, duck, bunny")->required();
  app.add_option("--models-dir", config.models_dir, "models directory (default: the build tree's)");
  app.add_option("--seconds", seconds, "simulated seconds to time (after the grasp settles), s")
      ->check(CLI::Range(0.5, 600.0));
  app.add_flag("--holds", holds, "also run the 10 s hold trials and print their slip");
  CLI11_PARSE(app, argc, argv);
  try {
    fg::sim::HandSim sim(config);
    bool held = true;
    if (holds) {
      for (const auto pair : fg::sim::suitable_holds(config.object)) {
        const auto r = fg::sim::run_hold_trial(&sim, pair, 10.0);
        std::printf("hold object=%s pair=%s held_s=10 dropped=%d slip_mm=%.3f displacement_mm=%.3f rotation_deg=%.2f\n",
                    config.object.c_str(), fg::sim::to_string(pair), r.dropped ? 1 : 0, r.slip_mm, r.displacement_mm,
                    r.rotation_deg);
        held = held && !r.dropped && r.slip_mm < 1.0;
      }
      sim.reset();
    }
    const fg::sim::ScriptedGrasp script(fg::sim::grasp_params(config.object), fg::sim::HoldPair::kRotaryPair);
    sim.schedule_pedestal_retraction(script.pedestal_delay());
    while (sim.time() < script.settled_time()) {
      sim.set_goals(script.goals_at(sim.time()));
      sim.step(5);
    }
    const int64_t steps0 = sim.steps();
    const double t0 = sim.time();
    const auto wall0 = std::chrono::steady_clock::now();
    while (sim.time() - t0 < seconds) {
      sim.set_goals(script.goals_at(sim.time()));
      sim.step(5);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double sim_s = sim.time() - t0;
    const int64_t steps = sim.steps() - steps0;
    std::printf("object=%s sim_s=%.2f wall_s=%.3f steps=%lld us_per_step=%.2f contacts=%d dropped=%d\n",
                config.object.c_str(), sim_s, wall, static_cast<long long>(steps), 1e6 * wall / steps,
                sim.object_hand_contacts(), sim.dropped() ? 1 : 0);
    std::printf("rtf=%.1f\n", sim_s / wall);
    return sim.dropped() || sim.diverged() || !held ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_bench: %s\n", e.what());
    return 3;
  }
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("sim_bench", do_main, argc, argv, 3); }
