// planner_bench: times SO3Plan on start/goal pairs from a case file.
//
//   planner_bench --cases FILE [--variant paper|fast] [--rho RAD] [--step-deg DEG]
//
// stdout: one line per case, `psi theta phi` (rad) with R_goal ~ Rz(phi) Rx(theta) Rz(psi) R_start
// (rotations about the hand frame's axes), or `none` if the planner found no plan; then
// `median_us=X p99_us=Y` over the per-case planning times (search plus path enumeration, and for the
// paper variant the goal's KD-tree whenever the goal changes). A summary (mean total rotation, count of
// `none`) goes to stderr.
// Exit codes: 0 done, 2 bad flag or case file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/planner/cases.hpp"
#include "fg/planner/fast_planner.hpp"
#include "fg/planner/paper_planner.hpp"

namespace {

using fg::planner::CasePair;
using fg::planner::SO3Plan;

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  // Nearest rank: the smallest value with at least p% of the samples at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

int do_main(int argc, char** argv) {
  CLI::App app{"Times SO3Plan (Alg. 1) on start/goal orientation pairs read from a file"};
  std::string cases_path;
  std::string variant = "fast";
  double rho = 0.2;
  double step_deg = 1.0;
  app.add_option("--cases", cases_path, "case file: one case per line, start `w x y z` then goal `w x y z`")
      ->required();
  app.add_option("--variant", variant, "planner variant: paper (Alg. 1 as written) or fast (closed form)")
      ->check(CLI::IsMember({"paper", "fast"}))
      ->capture_default_str();
  app.add_option("--rho", rho, "modal transition threshold rho, rad (> 0; paper variant)")->capture_default_str();
  app.add_option("--step-deg", step_deg, "rotational step sigma_R, deg (in (0, 90])")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (!std::isfinite(rho) || rho <= 0.0) {
    std::fprintf(stderr, "planner_bench: --rho must be a finite value > 0 rad (got %g)\n", rho);
    return 2;
  }
  if (!std::isfinite(step_deg) || step_deg <= 0.0 || step_deg > 90.0) {
    std::fprintf(stderr, "planner_bench: --step-deg must be in (0, 90] deg (got %g)\n", step_deg);
    return 2;
  }
  std::ifstream in(cases_path);
  if (!in) {
    std::fprintf(stderr, "planner_bench: cannot open case file '%s'\n", cases_path.c_str());
    return 2;
  }
  std::vector<CasePair> cases;
  std::string error;
  if (!fg::planner::parse_cases(in, &cases, &error)) {
    std::fprintf(stderr, "planner_bench: %s: %s\n", cases_path.c_str(), error.c_str());
    return 2;
  }
  if (cases.empty()) {
    std::fprintf(stderr, "planner_bench: %s holds no cases\n", cases_path.c_str());
    return 2;
  }

  const double step = step_deg * fg::planner::kDegToRad;
  const bool paper = variant == "paper";
  fg::planner::PaperPlanner paper_planner;
  std::vector<double> times_us;
  // Only the angles are kept: keeping every enumerated path would make each case fault in fresh pages
  // and time the kernel instead of the planner.
  struct Result {
    bool found;
    fg::planner::ZxzAngles angles;
  };
  std::vector<Result> plans;
  times_us.reserve(cases.size());
  plans.reserve(cases.size());
  for (const CasePair& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    SO3Plan plan = paper ? paper_planner.plan(c.start, c.goal, rho, step) : fg::planner::fast_plan(c.start, c.goal, step);
    const auto t1 = std::chrono::steady_clock::now();
    times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    plans.push_back(Result{plan.found, plan.angles});
  }

  std::size_t none = 0;
  double sum_rot = 0.0;
  for (const Result& p : plans) {
    if (!p.found) {
      ++none;
      std::printf("none\n");
      continue;
    }
    sum_rot += fg::planner::total_rotation(p.angles);
    std::printf("%.12f %.12f %.12f\n", p.angles.psi, p.angles.theta, p.angles.phi);
  }
  std::printf("median_us=%.3f p99_us=%.3f\n", percentile(times_us, 50.0), percentile(times_us, 99.0));
  std::fflush(stdout);
  const std::size_t found = plans.size() - none;
  std::fprintf(stderr, "planner_bench: variant=%s cases=%zu none=%zu mean_total_rotation_deg=%.3f\n",
               variant.c_str(), plans.size(), none,
               found ? sum_rot / static_cast<double>(found) / fg::planner::kDegToRad : 0.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("planner_bench", do_main, argc, argv, 1); }
