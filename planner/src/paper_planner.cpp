#include "fg/planner/paper_planner.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <nanoflann.hpp>

namespace fg::planner {

namespace {

constexpr int kEmbedDim = 6;

// A plan is accepted only if its end is within rho minus this margin, rad, so that recomputing
// dist_R along another arithmetic path (from the returned angles) can never land on the wrong side.
constexpr double kAcceptMargin = 1e-9;

using Embedded = std::array<double, kEmbedDim>;

// (cos r, sin r, cos p, sin p, cos y, sin y): see the header for why this is a lower bound of dist_R.
Embedded embed(const Rpy& a) {
  return {std::cos(a.roll), std::sin(a.roll), std::cos(a.pitch), std::sin(a.pitch), std::cos(a.yaw),
          std::sin(a.yaw)};
}

struct Cloud {
  std::vector<Embedded> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t idx, std::size_t dim) const { return pts[idx][dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox& /*bb*/) const { return false; }
};

// nanoflann result set that scores each candidate the tree hands it by its exact dist_R^2 and reports
// the best exact value as its pruning radius. Since the tree's (squared chord) distance is a lower
// bound of dist_R^2, no point that could beat the best is ever pruned.
class ExactPaperDistanceResult {
 public:
  using DistanceType = double;
  using IndexType = uint32_t;

  ExactPaperDistanceResult(const Rpy& query, const std::vector<Rpy>& rpy, double bound_sq)
      : query_(query), rpy_(rpy), best_sq_(bound_sq) {}

  bool full() const { return true; }
  std::size_t size() const { return found_ ? 1 : 0; }
  DistanceType worstDist() const { return best_sq_; }
  bool addPoint(DistanceType /*chord_sq*/, IndexType index) {
    const double d2 = paper_distance_sq(query_, rpy_[index]);
    if (d2 < best_sq_) {
      best_sq_ = d2;
      best_index_ = index;
      found_ = true;
    }
    return true;
  }
  bool found() const { return found_; }
  IndexType best_index() const { return best_index_; }
  double best_sq() const { return best_sq_; }

 private:
  Rpy query_;
  const std::vector<Rpy>& rpy_;
  double best_sq_;
  IndexType best_index_ = 0;
  bool found_ = false;
};

}  // namespace

struct GoalManifold::Tree {
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud,
                                                    kEmbedDim, uint32_t>;
  Cloud cloud;
  std::unique_ptr<Index> index;
};

std::vector<double> candidate_steps(double step) {
  if (!(step > 0.0) || step > kPi) throw std::invalid_argument("candidate_steps: step must be in (0, pi]");
  if (kPi / step > 1e7) throw std::invalid_argument("candidate_steps: step below 3.2e-7 rad (Sigma too large)");
  std::vector<double> sigma;
  const auto k_max = static_cast<std::size_t>(std::ceil(kPi / step - 1e-9)) - 1;  // k s < pi
  sigma.reserve(2 * k_max + 3);
  sigma.push_back(0.0);
  for (std::size_t k = 1; k <= k_max; ++k) {
    sigma.push_back(static_cast<double>(k) * step);
    sigma.push_back(-static_cast<double>(k) * step);
  }
  sigma.push_back(kPi);
  sigma.push_back(-kPi);
  return sigma;
}

GoalManifold::GoalManifold(const Quat& goal, double step)
    : goal_(goal.normalized()), step_(step), sigma_(candidate_steps(step)), tree_(std::make_unique<Tree>()) {
  const Mat3 rg = goal_.toRotationMatrix();
  rpy_.reserve(sigma_.size());
  tree_->cloud.pts.reserve(sigma_.size());
  for (double a : sigma_) {
    const Rpy r = rpy_from_matrix(rot_z(a) * rg);
    rpy_.push_back(r);
    tree_->cloud.pts.push_back(embed(r));
  }
  tree_->index = std::make_unique<Tree::Index>(kEmbedDim, tree_->cloud,
                                               nanoflann::KDTreeSingleIndexAdaptorParams(10));
}

GoalManifold::~GoalManifold() = default;

bool GoalManifold::same_goal(const Quat& goal, double step) const {
  const Quat g = goal.normalized();
  return step == step_ && g.coeffs() == goal_.coeffs();
}

std::optional<GoalManifold::Match> GoalManifold::closest(const Mat3& query, double bound) const {
  return closest(rpy_from_matrix(query), bound);
}

std::optional<GoalManifold::Match> GoalManifold::closest(const Rpy& query, double bound) const {
  const double bound_sq = std::isinf(bound) ? std::numeric_limits<double>::infinity() : bound * bound;
  ExactPaperDistanceResult result(query, rpy_, bound_sq);
  const Embedded q = embed(query);
  tree_->index->findNeighbors(result, q.data(), nanoflann::SearchParams());
  if (!result.found()) return std::nullopt;
  Match m;
  m.index = result.best_index();
  m.alpha = sigma_[m.index];
  m.distance = std::sqrt(result.best_sq());
  return m;
}

const GoalManifold& PaperPlanner::manifold_for(const Quat& goal, double step) {
  if (!manifold_ || !manifold_->same_goal(goal, step)) {
    const bool same_step = manifold_ && manifold_->step() == step;
    manifold_ = std::make_unique<GoalManifold>(goal, step);
    ++builds_;
    if (!same_step) {
      rx_.clear();
      rx_.reserve(manifold_->size());
      for (double a : manifold_->sigma()) rx_.push_back(rot_x(a));
    }
  }
  return *manifold_;
}

SO3Plan PaperPlanner::plan(const Quat& start, const Quat& goal, double rho, double step, const PlanTiming& timing,
                           std::size_t max_waypoints) {
  if (!(rho > 0.0)) throw std::invalid_argument("PaperPlanner::plan: rho must be > 0");
  const GoalManifold& m = manifold_for(goal, step);
  const std::vector<double>& sigma = m.sigma();
  const Quat qs = start.normalized();
  const Mat3 rs = qs.toRotationMatrix();
  const Rpy goal_rpy = rpy_from_matrix(m.goal().toRotationMatrix());

  SO3Plan plan;
  plan.variant = Variant::kPaper;
  double best_seen = std::numeric_limits<double>::infinity();
  std::size_t tried = 0;
  bool found = false;
  for (std::size_t i = 0; i < sigma.size() && !found && tried < cfg_.max_candidates; ++i) {
    const double psi = sigma[i];
    const Mat3 rz_rs = rot_z(psi) * rs;
    for (std::size_t j = 0; j < sigma.size() && tried < cfg_.max_candidates; ++j) {
      ++tried;
      const Mat3 r_star = rx_[j] * rz_rs;  // R* = Rx(theta) Rz(psi) R_s
      const auto match = m.closest(r_star, rho);
      if (!match) continue;
      // Alg. 1 line 8 holds (dist_R(Rz(alpha) R_g, R*) < rho). Check the plan's end itself too: the two
      // are equal in exact arithmetic (dist_R is invariant under a common z rotation).
      const ZxzAngles angles{psi, sigma[j], wrap_angle(-match->alpha)};
      const Rpy end_rpy = rpy_from_matrix(rot_z(angles.phi) * r_star);
      const double residual = paper_distance(end_rpy, goal_rpy);
      best_seen = std::min(best_seen, residual);
      if (residual < rho - kAcceptMargin) {
        plan.angles = angles;
        found = true;
        break;
      }
    }
  }
  plan.candidates = tried;
  plan.found = found;
  if (!found) {
    plan.residual_paper = best_seen;
    plan.residual_geodesic = std::numeric_limits<double>::infinity();
    return plan;
  }
  enumerate_plan(qs, step, timing, max_waypoints, &plan);
  const Quat end = plan.waypoints.back().orientation;
  plan.residual_paper = paper_distance(end, m.goal());
  plan.residual_geodesic = geodesic_distance(end, m.goal());
  return plan;
}

}  // namespace fg::planner
