#include <cmath>

#include <gtest/gtest.h>

#include "fg/planner/cases.hpp"
#include "fg/planner/completeness.hpp"
#include "fg/planner/fast_planner.hpp"

namespace fg::planner {
namespace {

// The acceptance: >= 100,000 seeded random pairs, every plan within 1e-6 rad (geodesic).
TEST(FastPlanner, CompleteAndExactOn100kRandomPairs) {
  CompletenessOptions opt;
  opt.variant = Variant::kFast;
  const auto rep = run_completeness(random_pairs(100000, 1), opt);
  EXPECT_EQ(rep.cases, 100000u);
  EXPECT_EQ(rep.failures, 0u) << (rep.examples.empty() ? "" : rep.examples.front());
  EXPECT_LT(rep.max_residual, 1e-6);
}

TEST(FastPlanner, CompleteAndExactOnEdgeCases) {
  CompletenessOptions opt;
  opt.variant = Variant::kFast;
  const auto rep = run_completeness(edge_case_pairs(), opt);
  EXPECT_EQ(rep.failures, 0u) << (rep.examples.empty() ? "" : rep.examples.front());
  EXPECT_LT(rep.max_residual, 1e-6);
}

TEST(FastPlanner, KnownDecompositions) {
  const Quat s(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()));
  // Identity.
  ZxzAngles a = fast_solve(s, s);
  EXPECT_EQ(total_rotation(a), 0.0);
  // Pure z rotation: one action.
  a = fast_solve(s, quat_z(-2.0) * s);
  EXPECT_NEAR(a.psi, -2.0, 1e-12);
  EXPECT_EQ(a.theta, 0.0);
  EXPECT_EQ(a.phi, 0.0);
  // Pure x rotation.
  a = fast_solve(s, quat_x(1.1) * s);
  EXPECT_NEAR(a.theta, 1.1, 1e-12);
  EXPECT_NEAR(std::abs(a.psi) + std::abs(a.phi), 0.0, 1e-12);
  // 180 deg about x: theta = +-pi, no z.
  a = fast_solve(s, quat_x(kPi) * s);
  EXPECT_NEAR(std::abs(a.theta), kPi, 1e-9);
  EXPECT_NEAR(std::abs(a.psi) + std::abs(a.phi), 0.0, 1e-9);
  // 180 deg about y = Rz(pi/2) Rx(pi) Rz(-pi/2), or equivalently Rz(pi) Rx(pi) in one z: total pi + pi.
  a = fast_solve(Quat::Identity(), Quat(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY())));
  EXPECT_NEAR(total_rotation(a), 2 * kPi, 1e-9);
  EXPECT_LT(geodesic_distance(apply_zxz(a, Quat::Identity()), Quat(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY()))),
            1e-9);
}

TEST(FastPlanner, PicksTheShortestOfTheTwoEquivalentSolutions) {
  for (const CasePair& c : random_pairs(5000, 11)) {
    const ZxzAngles a = fast_solve(c.start, c.goal);
    const ZxzAngles b{wrap_angle(a.psi + kPi), -a.theta, wrap_angle(a.phi + kPi)};
    EXPECT_LT(geodesic_distance(apply_zxz(b, c.start), c.goal), 1e-9);  // b is indeed equivalent
    EXPECT_LE(total_rotation(a), total_rotation(b) + 1e-12);
    for (double v : {a.psi, a.theta, a.phi}) {
      EXPECT_GT(v, -kPi - 1e-15);
      EXPECT_LE(v, kPi + 1e-15);
    }
  }
}

TEST(FastPlanner, ModeWeightsKeepTheShortestSolution) {
  // The two equivalent solutions have the same |theta|, so per-mode weights can only re-rank them by
  // |psi| + |phi|, exactly as the unweighted total does: the choice must not change (and stay exact).
  FastConfig heavy_z;
  heavy_z.weight_z = 10.0;
  heavy_z.weight_x = 0.1;
  for (const CasePair& c : random_pairs(2000, 5)) {
    const ZxzAngles plain = fast_solve(c.start, c.goal);
    const ZxzAngles w = fast_solve(c.start, c.goal, heavy_z);
    EXPECT_LT(geodesic_distance(apply_zxz(w, c.start), c.goal), 1e-9);
    EXPECT_NEAR(total_rotation(w), total_rotation(plain), 1e-9);
  }
}

TEST(FastPlanner, RegraspCostSplitsLongZAtThetaPi) {
  FastConfig cfg;
  cfg.regrasp_cost = 1.0;  // one regrasp costs as much as 1 rad of rotation
  cfg.palm_stroke_rad = 110.0 * kDegToRad;
  // D = Rz(3.0) Rx(pi): theta = pi, only phi - psi = 3.0 is fixed. 3.0 rad > one stroke (1.92 rad):
  // putting it all in one z needs a regrasp; splitting 1.5 / 1.5 around the x flip needs none.
  const Quat goal = quat_z(3.0) * quat_x(kPi);
  const ZxzAngles a = fast_solve(Quat::Identity(), goal, cfg);
  EXPECT_LT(geodesic_distance(apply_zxz(a, Quat::Identity()), goal), 1e-9);
  EXPECT_NEAR(std::abs(a.psi), 1.5, 1e-9);
  EXPECT_NEAR(std::abs(a.phi), 1.5, 1e-9);
  const ZxzAngles plain = fast_solve(Quat::Identity(), goal);
  EXPECT_NEAR(std::abs(plain.psi) + std::abs(plain.phi), 3.0, 1e-9);
  EXPECT_TRUE(plain.psi == 0.0 || plain.phi == 0.0);
}

TEST(FastPlanner, PlanCarriesResidualsAndPath) {
  const auto pairs = random_pairs(50, 9);
  for (const CasePair& c : pairs) {
    const SO3Plan p = fast_plan(c.start, c.goal, 1.0 * kDegToRad);
    EXPECT_TRUE(p.found);
    EXPECT_LT(p.residual_geodesic, 1e-6);
    EXPECT_LT(p.residual_paper, 1e-6);
    EXPECT_EQ(p.candidates, 0u);
    EXPECT_GE(p.waypoints.size(), 2u);
  }
}

}  // namespace
}  // namespace fg::planner
