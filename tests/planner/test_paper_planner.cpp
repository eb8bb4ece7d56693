#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "fg/planner/cases.hpp"
#include "fg/planner/completeness.hpp"
#include "fg/planner/paper_planner.hpp"

namespace fg::planner {
namespace {

constexpr double kRho = 0.2;

TEST(PaperPlanner, CandidateStepsAreOrderedOutward) {
  const auto s = candidate_steps(1.0 * kDegToRad);
  ASSERT_EQ(s.size(), 361u);  // 0, +-1..+-179 deg, pi, -pi
  EXPECT_EQ(s[0], 0.0);
  EXPECT_NEAR(s[1], kDegToRad, 1e-15);
  EXPECT_NEAR(s[2], -kDegToRad, 1e-15);
  EXPECT_NEAR(s[357], 179 * kDegToRad, 1e-12);
  EXPECT_EQ(s[359], kPi);
  EXPECT_EQ(s[360], -kPi);
  const auto q = candidate_steps(kPi / 2);
  ASSERT_EQ(q.size(), 5u);  // 0, pi/2, -pi/2, pi, -pi
  EXPECT_EQ(q[1], kPi / 2);
  EXPECT_EQ(q[3], kPi);
  const auto odd = candidate_steps(0.7);  // 0.7, 1.4, 2.1, 2.8 < pi
  ASSERT_EQ(odd.size(), 11u);
  EXPECT_EQ(odd[9], kPi);
  EXPECT_THROW(candidate_steps(0.0), std::invalid_argument);
}

// Brute force: the manifold point minimising dist_R.
GoalManifold::Match brute_closest(const GoalManifold& m, const Mat3& query) {
  GoalManifold::Match best;
  best.distance = std::numeric_limits<double>::infinity();
  const Mat3 rg = m.goal().toRotationMatrix();
  for (std::size_t i = 0; i < m.sigma().size(); ++i) {
    const double d = paper_distance(rot_z(m.sigma()[i]) * rg, query);
    if (d < best.distance) {
      best.distance = d;
      best.index = i;
      best.alpha = m.sigma()[i];
    }
  }
  return best;
}

TEST(PaperPlanner, KdQueryReturnsTheExactDistRMinimiser) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n(0.0, 1.0);
  auto pairs = random_pairs(300, 23);
  // Goals at and near the RPY gimbal lock, and queries near the yaw wrap: where a plain KD-tree on
  // RPY coordinates would return the wrong neighbour.
  for (double e : {0.0, 1e-6, 1e-3, 0.05}) {
    for (double sgn : {1.0, -1.0}) {
      const Quat g(Eigen::AngleAxisd(sgn * (kPi / 2 - e), Eigen::Vector3d::UnitY()));
      pairs.push_back(CasePair{random_pairs(1, 100 + pairs.size())[0].start, quat_z(0.3) * g, "lock"});
    }
  }
  for (double step_deg : {1.0, 7.0}) {
    for (const CasePair& c : pairs) {
      const GoalManifold m(c.goal, step_deg * kDegToRad);
      // Queries: random, and small perturbations of manifold points (near-hits, including yaw ~ +-pi).
      std::vector<Mat3> queries = {c.start.toRotationMatrix()};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d axis(n(rng), n(rng), n(rng));
        const double a = m.sigma()[static_cast<std::size_t>(rng() % m.size())];
        queries.push_back(Eigen::AngleAxisd(0.05 * (k + 1), axis.normalized()).toRotationMatrix() * rot_z(a) *
                          c.goal.toRotationMatrix());
      }
      for (const Mat3& q : queries) {
        const auto expect = brute_closest(m, q);
        const auto got = m.closest(q, std::numeric_limits<double>::infinity());
        ASSERT_TRUE(got.has_value());
        EXPECT_NEAR(got->distance, expect.distance, 1e-12);
        const auto bounded = m.closest(q, kRho);
        EXPECT_EQ(bounded.has_value(), expect.distance < kRho);
        if (bounded) {
          EXPECT_NEAR(bounded->distance, expect.distance, 1e-12);
        }
      }
    }
  }
}

TEST(PaperPlanner, GoalManifoldIsBuiltOncePerGoal) {
  PaperPlanner dut;
  const auto pairs = random_pairs(3, 4);
  const double step = 2.0 * kDegToRad;
  for (int i = 0; i < 3; ++i) dut.plan(pairs[i].start, pairs[0].goal, kRho, step);
  EXPECT_EQ(dut.manifold_builds(), 1u);
  dut.plan(pairs[0].start, pairs[1].goal, kRho, step);
  EXPECT_EQ(dut.manifold_builds(), 2u);
  dut.plan(pairs[0].start, pairs[1].goal, kRho, 3.0 * kDegToRad);  // same goal, new step: new Sigma
  EXPECT_EQ(dut.manifold_builds(), 3u);
}

// Alg. 1 as written: psi is the outer loop, theta the inner, both in Sigma's order; the first pair
// whose closest manifold point is within rho wins. Checked against a brute-force search.
TEST(PaperPlanner, FollowsTheListedSearchOrder) {
  const double step = 10.0 * kDegToRad;
  const auto sigma = candidate_steps(step);
  PaperPlanner dut;
  for (const CasePair& c : random_pairs(40, 31)) {
    const SO3Plan p = dut.plan(c.start, c.goal, kRho, step);
    ASSERT_TRUE(p.found);
    const GoalManifold m(c.goal, step);
    std::size_t order = 0, expected_order = 0;
    bool found = false;
    for (double psi : sigma) {
      for (double theta : sigma) {
        ++order;
        const Mat3 r_star = rot_x(theta) * rot_z(psi) * c.start.toRotationMatrix();
        if (brute_closest(m, r_star).distance < kRho) {
          found = true;
          expected_order = order;
          EXPECT_EQ(p.angles.psi, psi);
          EXPECT_EQ(p.angles.theta, theta);
          break;
        }
      }
      if (found) break;
    }
    ASSERT_TRUE(found);
    EXPECT_EQ(p.candidates, expected_order);
    EXPECT_LT(paper_distance(apply_zxz(p.angles, c.start), c.goal), kRho);
  }
}

TEST(PaperPlanner, CompleteOnEdgeCasesAtOneDegree) {
  CompletenessOptions opt;
  opt.variant = Variant::kPaper;
  const auto rep = run_completeness(edge_case_pairs(), opt);
  EXPECT_EQ(rep.failures, 0u) << (rep.examples.empty() ? "" : rep.examples.front());
  EXPECT_LT(rep.max_residual, kRho);
}

// A seeded sample at 1 deg (the full 100,000 runs as `planner_completeness --n 100000`: ~5 min).
TEST(PaperPlanner, CompleteOnRandomSampleAtOneDegree) {
  CompletenessOptions opt;
  opt.variant = Variant::kPaper;
  const auto rep = run_completeness(random_pairs(2000, 2), opt);
  EXPECT_EQ(rep.cases, 2000u);
  EXPECT_EQ(rep.failures, 0u) << (rep.examples.empty() ? "" : rep.examples.front());
  EXPECT_LT(rep.max_residual, kRho);
}

TEST(PaperPlanner, ExhaustedSearchSaysSoInsteadOfReturningAWrongPlan) {
  PaperConfig cfg;
  cfg.max_candidates = 1;
  PaperPlanner dut(cfg);
  const SO3Plan p = dut.plan(Quat::Identity(), quat_x(2.0), kRho, kDegToRad);
  EXPECT_FALSE(p.found);
  EXPECT_EQ(p.candidates, 1u);
  EXPECT_TRUE(p.waypoints.empty());
  EXPECT_THROW(dut.plan(Quat::Identity(), quat_x(2.0), 0.0, kDegToRad), std::invalid_argument);
}

TEST(PaperPlanner, SmallRotationsConnectAtOnce) {
  PaperPlanner dut;
  const Quat s(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 0, 1).normalized()));
  const SO3Plan p = dut.plan(s, quat_x(0.05) * s, kRho, kDegToRad);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.candidates, 1u);  // psi = theta = 0 is already within rho
  EXPECT_EQ(p.angles.psi, 0.0);
  EXPECT_EQ(p.angles.theta, 0.0);
  EXPECT_LT(p.residual_paper, kRho);
}

}  // namespace
}  // namespace fg::planner
