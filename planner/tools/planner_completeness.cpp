// planner_completeness: the completeness check of SO3Plan over N seeded random start/goal pairs plus
// the edge cases (identity, theta = 0 and pi, 180 deg flips, all 24 x 24 cube orientations, RPY gimbal
// lock). The paper variant must end within rho by dist_R, the fast variant within 1e-6 rad geodesic.
//
//   planner_completeness --n 100000 [--variant paper|fast|both] [--seed S] [--rho RAD] [--step-deg DEG]
//
// Prints one line per variant:
//   completeness variant=V cases=C failures=F max_residual=R mean_total_rotation_deg=M seconds=S
// and up to 10 failing cases. Exit codes: 0 all plans good, 1 some plan failed, 2 bad flag.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/planner/cases.hpp"
#include "fg/planner/completeness.hpp"

namespace {

using fg::planner::Variant;

int do_main(int argc, char** argv) {
  CLI::App app{"Completeness check of SO3Plan over seeded random pairs and edge cases"};
  std::size_t n = 100000;
  uint64_t seed = 1;
  std::string variant = "both";
  double rho = 0.2;
  double step_deg = 1.0;
  bool edge = true;
  app.add_option("--n", n, "number of seeded random start/goal pairs")->capture_default_str();
  app.add_option("--seed", seed, "seed of the random pairs (std::mt19937_64)")->capture_default_str();
  app.add_option("--variant", variant, "paper, fast or both")
      ->check(CLI::IsMember({"paper", "fast", "both"}))
      ->capture_default_str();
  app.add_option("--rho", rho, "modal transition threshold rho, rad (> 0)")->capture_default_str();
  app.add_option("--step-deg", step_deg, "rotational step sigma_R, deg (in (0, 90])")->capture_default_str();
  app.add_flag("!--no-edge-cases", edge, "skip the edge cases");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (!std::isfinite(rho) || rho <= 0.0) {
    std::fprintf(stderr, "planner_completeness: --rho must be > 0 rad\n");
    return 2;
  }
  if (!std::isfinite(step_deg) || step_deg <= 0.0 || step_deg > 90.0) {
    std::fprintf(stderr, "planner_completeness: --step-deg must be in (0, 90] deg\n");
    return 2;
  }

  std::vector<fg::planner::CasePair> cases = fg::planner::random_pairs(n, seed);
  if (edge) {
    const auto e = fg::planner::edge_case_pairs();
    cases.insert(cases.end(), e.begin(), e.end());
  }
  std::vector<Variant> variants;
  if (variant != "paper") variants.push_back(Variant::kFast);
  if (variant != "fast") variants.push_back(Variant::kPaper);

  bool all_ok = true;
  for (Variant v : variants) {
    fg::planner::CompletenessOptions opt;
    opt.variant = v;
    opt.rho = rho;
    opt.step = step_deg * fg::planner::kDegToRad;
    const auto t0 = std::chrono::steady_clock::now();
    const auto rep = fg::planner::run_completeness(cases, opt);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("completeness variant=%s cases=%zu failures=%zu max_residual=%.6g mean_total_rotation_deg=%.3f "
                "seconds=%.1f\n",
                fg::planner::to_string(v), rep.cases, rep.failures, rep.max_residual,
                rep.mean_total_rotation / fg::planner::kDegToRad, secs);
    for (const auto& ex : rep.examples) std::printf("  failed: %s\n", ex.c_str());
    std::fflush(stdout);
    all_ok = all_ok && rep.failures == 0;
  }
  return all_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("planner_completeness", do_main, argc, argv, 1); }
