#include "fg/planner/cases.hpp"

#include <cmath>
#include <random>
#include <sstream>

namespace fg::planner {

namespace {

constexpr double kUnitTol = 1e-3;

bool read_quat(std::istringstream& ss, Quat* q) {
  double v[4];
  for (double& x : v) {
    if (!(ss >> x)) return false;
  }
  *q = Quat(v[0], v[1], v[2], v[3]);
  return true;
}

Quat random_quat(std::mt19937_64& rng) {
  // Normalised 4D Gaussian: uniform on S^3, i.e. Haar-uniform on SO(3).
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    Quat q(n(rng), n(rng), n(rng), n(rng));
    const double norm = q.norm();
    if (norm > 1e-6) return Quat(q.coeffs() / norm);
  }
}

Quat axis_angle(double angle, const Eigen::Vector3d& axis) {
  return Quat(Eigen::AngleAxisd(angle, axis.normalized()));
}

}  // namespace

bool parse_cases(std::istream& in, std::vector<CasePair>* out, std::string* error) {
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    CasePair c;
    std::string extra;
    if (!read_quat(ss, &c.start) || !read_quat(ss, &c.goal) || (ss >> extra)) {
      *error = "line " + std::to_string(lineno) + ": expected 8 numbers `w x y z w x y z`, got: " + line;
      return false;
    }
    for (const Quat* q : {&c.start, &c.goal}) {
      if (!q->coeffs().allFinite()) {
        *error = "line " + std::to_string(lineno) + ": non-finite quaternion";
        return false;
      }
      if (std::abs(q->norm() - 1.0) > kUnitTol) {
        *error = "line " + std::to_string(lineno) + ": quaternion is not unit (|q| = " +
                 std::to_string(q->norm()) + ")";
        return false;
      }
    }
    c.start.normalize();
    c.goal.normalize();
    c.label = "line " + std::to_string(lineno);
    out->push_back(c);
  }
  if (in.bad()) {
    *error = "read error";
    return false;
  }
  return true;
}

std::vector<CasePair> random_pairs(std::size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<CasePair> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    CasePair c;
    c.start = random_quat(rng);
    c.goal = random_quat(rng);
    c.label = "random " + std::to_string(i);
    out.push_back(c);
  }
  return out;
}

std::vector<Quat> cube_orientations() {
  std::vector<Quat> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Mat3 m = Mat3::Zero();
      for (int r = 0; r < 3; ++r) m(r, p[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
      if (m.determinant() > 0.0) out.emplace_back(m);
    }
  }
  return out;
}

std::vector<CasePair> edge_case_pairs() {
  std::vector<CasePair> out;
  auto add = [&](const Quat& s, const Quat& g, const std::string& label) {
    out.push_back(CasePair{s.normalized(), g.normalized(), label});
  };
  std::mt19937_64 rng(20220101);
  std::vector<Quat> starts = {Quat::Identity()};
  for (int i = 0; i < 6; ++i) starts.push_back(random_quat(rng));
  for (const Quat& q : cube_orientations()) starts.push_back(q);

  const double tiny[] = {0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-3};
  for (std::size_t si = 0; si < starts.size(); ++si) {
    const Quat& s = starts[si];
    const std::string tag = " start " + std::to_string(si);
    add(s, s, "identity" + tag);
    add(s, Quat(-s.coeffs()), "identity (negated quaternion)" + tag);
    // theta = 0: a pure z rotation, including the +-pi ends and tiny angles.
    for (double a : {1e-9, 0.3, -2.0, kPi / 2, kPi, -kPi, kPi - 1e-9}) add(s, quat_z(a) * s, "theta=0" + tag);
    // theta = pi exactly and nearly.
    for (double e : tiny) {
      add(s, quat_z(0.7) * quat_x(kPi - e) * quat_z(-1.1) * s, "theta=pi-e" + tag);
      add(s, quat_z(0.4) * quat_x(e) * quat_z(2.5) * s, "theta=e" + tag);
    }
    // 180 deg flips about many axes.
    for (const Eigen::Vector3d& axis :
         {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 1, 0),
          Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(0, 1, 1), Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-1, 2, 0.5)}) {
      add(s, axis_angle(kPi, axis) * s, "flip180" + tag);
    }
  }
  // All pairs of the 24 cube orientations (includes every face-to-face reorientation).
  const std::vector<Quat> cube = cube_orientations();
  for (std::size_t i = 0; i < cube.size(); ++i)
    for (std::size_t j = 0; j < cube.size(); ++j)
      add(cube[i], cube[j], "cube " + std::to_string(i) + "->" + std::to_string(j));
  // Goals at and near the RPY gimbal lock (pitch = +-90 deg), where dist_R is ill-conditioned.
  for (double e : {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.01, 0.03, 0.1}) {
    for (double sign : {1.0, -1.0}) {
      for (int k = 0; k < 4; ++k) {
        const Quat g = quat_z(0.5 * k - 1.0) * Quat(Eigen::AngleAxisd(sign * (kPi / 2 - e), Eigen::Vector3d::UnitY())) *
                       quat_x(0.3 * k);
        add(random_quat(rng), g, "pitch lock e=" + std::to_string(e));
        add(g, random_quat(rng), "start at pitch lock e=" + std::to_string(e));
      }
    }
  }
  return out;
}

}  // namespace fg::planner
