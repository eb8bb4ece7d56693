// The trajectories of several runs of one task in one plot, with their mean (the paper's Fig. 8(a)):
// reads each run folder's trajectory.csv (simulator truth) and writes a PNG.
//
//   plot_trajectories RUN_DIR... --png FILE [--title TEXT]
//
// A folder without a readable trajectory.csv is named and left out. Last line:
// `runs=N plotted=M mean_until_s=T` (T: the end of the shortest plotted run, -1 with fewer than two).
// Exit codes: 0 written, 2 bad flags or the PNG cannot be written, 3 no folder had a readable trajectory.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "fg/common/log.hpp"
#include "fg/common/main_guard.hpp"
#include "fg/controller/trajectories.hpp"

namespace {
using namespace fg;

int do_main(int argc, char** argv) {
  log::set_process_name("plot_trajectories");
  std::vector<std::string> dirs;
  std::string png, title;
  CLI::App app{"Plot the truth trajectories of several run folders, and their mean, in one PNG"};
  app.add_option("dirs", dirs, "run folders, each holding the trajectory.csv launch.sh wrote")->required();
  app.add_option("--png", png, "the PNG to write")->required();
  app.add_option("--title", title, "the plot's title (default: the number of runs)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::vector<controller::RunTrajectory> runs;
  for (const std::string& d : dirs) {
    try {
      runs.push_back(controller::read_run_trajectory(d));
    } catch (const std::exception& e) {
      FG_LOG_ERROR("%s: left out: %s", d.c_str(), e.what());
    }
  }
  if (title.empty()) title = std::to_string(runs.size()) + " runs, truth";
  double mean_until = -1.0;
  const bool wrote = controller::plot_run_trajectories(runs, png, title, &mean_until);
  if (!wrote) FG_LOG_ERROR("cannot write %s", png.c_str());
  std::printf("runs=%zu plotted=%zu mean_until_s=%.1f\n", dirs.size(), runs.size(), mean_until);
  if (runs.empty()) return 3;
  return wrote ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("plot_trajectories", do_main, argc, argv, 3); }
