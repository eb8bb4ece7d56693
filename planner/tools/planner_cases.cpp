// planner_cases: writes seeded random start/goal orientation pairs (Haar-uniform) in planner_bench's
// case-file format, one `w x y z w x y z` line per case, optionally followed by the edge cases.
//
//   planner_cases --n 1000 [--seed S] [--edge-cases] > cases.txt
//
// Exit codes: 0 written, 2 bad flag.
#include <cstdio>
#include <vector>

#include <CLI/CLI.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/planner/cases.hpp"

namespace {

int do_main(int argc, char** argv) {
  CLI::App app{"Writes seeded random start/goal quaternion pairs for planner_bench"};
  std::size_t n = 1000;
  uint64_t seed = 1;
  bool edge = false;
  app.add_option("--n", n, "number of random pairs")->capture_default_str();
  app.add_option("--seed", seed, "seed (std::mt19937_64)")->capture_default_str();
  app.add_flag("--edge-cases", edge, "append the edge cases (identity, theta = 0/pi, flips, cube, gimbal lock)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  std::vector<fg::planner::CasePair> cases = fg::planner::random_pairs(n, seed);
  if (edge) {
    const auto e = fg::planner::edge_case_pairs();
    cases.insert(cases.end(), e.begin(), e.end());
  }
  for (const auto& c : cases) {
    std::printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", c.start.w(), c.start.x(), c.start.y(),
                c.start.z(), c.goal.w(), c.goal.x(), c.goal.y(), c.goal.z());
  }
  return std::fflush(stdout) == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("planner_cases", do_main, argc, argv, 1); }
