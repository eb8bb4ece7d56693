// The `paper` variant of SO3Plan: Alg. 1 of Morgan et al. (RA-L 2022) as written.
//
//   Sigma = [0, s, -s, 2s, -2s, ..., pi, -pi]                  candidate steps
//   M = [Rz(a) R_g for a in Sigma]                             expanded goal z-manifold, in a KD-tree
//   for psi in Sigma: for theta in Sigma:                      outward search, psi outer
//     R* = Rx(theta) Rz(psi) R_s;  a = KD.closest(R*)          closest manifold point by dist_R
//     if dist_R(Rz(a) R_g, R*) < rho: stop
//   enumerate the plan every s from R_s
//
// Sign: the manifold point Rz(a) R_g ~ R* means R_g ~ Rz(-a) R*, so the plan's phi is -a (the paper's
// listing reuses the letter phi for both).
//
// KD-tree metric vs dist_R: every manifold point and query is embedded as (cos r, sin r, cos p, sin p,
// cos y, sin y) of its roll/pitch/yaw (rotation.hpp), which removes the +-pi wrap of roll and yaw. Per
// angle the chord 2 sin(|d|/2) is <= the wrapped difference |d|, so the embedding's L2 distance is a
// lower bound of dist_R. The query is a branch-and-bound in nanoflann with a result set that scores each
// candidate by its EXACT dist_R and prunes with the best exact value so far: the answer is the manifold
// point minimising dist_R, not merely the nearest in the embedding. Gimbal lock is handled by the RPY
// extraction (one RPY triple per rotation), and every accepted plan is re-checked with dist_R between the
// plan's end and the goal, so a rounding difference can never accept a plan outside rho.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "fg/planner/plan.hpp"
#include "fg/planner/rotation.hpp"

namespace fg::planner {

// Sigma for step s: 0, s, -s, ..., k s, -k s (k s < pi), then pi, -pi. s in (0, pi] and not below
// 3.2e-7 rad (2e7 entries); throws std::invalid_argument otherwise.
std::vector<double> candidate_steps(double step);

// The goal's expanded z-manifold and its KD-tree. Built once per (goal, step); immutable after.
class GoalManifold {
 public:
  GoalManifold(const Quat& goal, double step);
  ~GoalManifold();
  GoalManifold(const GoalManifold&) = delete;
  GoalManifold& operator=(const GoalManifold&) = delete;

  struct Match {
    std::size_t index = 0;  // into sigma()
    double alpha = 0.0;     // manifold point Rz(alpha) R_g
    double distance = 0.0;  // dist_R(Rz(alpha) R_g, query), rad
  };

  // The manifold point minimising dist_R to `query` (exact), if its distance is < bound; nullopt if no
  // point is closer than bound. With bound = infinity this is the plain closest-point query.
  std::optional<Match> closest(const Mat3& query, double bound) const;
  std::optional<Match> closest(const Rpy& query, double bound) const;

  bool same_goal(const Quat& goal, double step) const;
  const std::vector<double>& sigma() const { return sigma_; }
  std::size_t size() const { return sigma_.size(); }
  const Quat& goal() const { return goal_; }
  double step() const { return step_; }

 private:
  struct Tree;
  Quat goal_;
  double step_;
  std::vector<double> sigma_;
  std::vector<Rpy> rpy_;  // per manifold point
  std::unique_ptr<Tree> tree_;
};

struct PaperConfig {
  // The search tries at most this many (psi, theta) pairs before giving up (the full grid is
  // |Sigma|^2; the default never binds for step >= 0.5 deg).
  std::size_t max_candidates = 2'000'000;
};

// Alg. 1 with a cached goal manifold: consecutive calls for the same goal and step reuse the KD-tree.
class PaperPlanner {
 public:
  explicit PaperPlanner(PaperConfig cfg = {}) : cfg_(cfg) {}

  // rho > 0 rad, step in (0, pi] rad. plan.found is false if no (psi, theta) in the grid connects
  // (the residual fields then hold the best dist_R seen).
  SO3Plan plan(const Quat& start, const Quat& goal, double rho, double step, const PlanTiming& timing = {},
               std::size_t max_waypoints = kDefaultMaxWaypoints);

  // The manifold for (goal, step), built if it is not the cached one.
  const GoalManifold& manifold_for(const Quat& goal, double step);
  std::size_t manifold_builds() const { return builds_; }

 private:
  PaperConfig cfg_;
  std::unique_ptr<GoalManifold> manifold_;
  std::vector<Mat3> rx_;  // Rx(sigma[i]) for the cached manifold's Sigma
  std::size_t builds_ = 0;
};

}  // namespace fg::planner
