#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fg/planner/cases.hpp"
#include "fg/planner/rotation.hpp"

namespace fg::planner {
namespace {

Mat3 rpy_matrix(const Rpy& a) {
  return rot_z(a.yaw) * Eigen::AngleAxisd(a.pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() * rot_x(a.roll);
}

TEST(Rotation, WrapAngleIsInHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(2 * kPi + 0.25), 0.25, 1e-12);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(w - a, 2 * kPi), 0.0, 1e-12);
  }
}

TEST(Rotation, AxisRotationsMatchEigen) {
  for (double a : {-3.0, -0.5, 0.0, 0.7, 2.9}) {
    EXPECT_TRUE(rot_x(a).isApprox(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-14));
    EXPECT_TRUE(rot_z(a).isApprox(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-14));
    EXPECT_TRUE(quat_x(a).toRotationMatrix().isApprox(rot_x(a), 1e-14));
    EXPECT_TRUE(quat_z(a).toRotationMatrix().isApprox(rot_z(a), 1e-14));
  }
}

TEST(Rotation, ZxzIsLeftMultiplicationAboutHandAxes) {
  const Quat start(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, 3).normalized()));
  const ZxzAngles a{0.3, -1.2, 2.0};
  const Mat3 expected = rot_z(a.phi) * rot_x(a.theta) * rot_z(a.psi) * start.toRotationMatrix();
  EXPECT_TRUE(apply_zxz(a, start).toRotationMatrix().isApprox(expected, 1e-14));
  EXPECT_TRUE(apply_zxz(a, start.toRotationMatrix()).isApprox(expected, 1e-14));
  EXPECT_NEAR(total_rotation(a), 3.5, 1e-15);
}

TEST(Rotation, RpyRoundTripsAwayFromGimbalLock) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-kPi, kPi), p(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int i = 0; i < 2000; ++i) {
    const Rpy in{u(rng), p(rng), u(rng)};
    const Rpy out = rpy_from_matrix(rpy_matrix(in));
    EXPECT_NEAR(wrap_angle(out.roll - in.roll), 0.0, 1e-9);
    EXPECT_NEAR(out.pitch - in.pitch, 0.0, 1e-9);
    EXPECT_NEAR(wrap_angle(out.yaw - in.yaw), 0.0, 1e-9);
  }
}

TEST(Rotation, RpyAtGimbalLockPutsAllZRotationInYaw) {
  for (double sign : {1.0, -1.0}) {
    for (double r : {-2.0, 0.0, 0.4, 3.0}) {
      const Rpy in{r, sign * kPi / 2, 0.9};
      const Mat3 m = rpy_matrix(in);
      const Rpy out = rpy_from_matrix(m);
      EXPECT_EQ(out.roll, 0.0);
      EXPECT_NEAR(out.pitch, sign * kPi / 2, 1e-7);
      // Whatever split is chosen, it must represent the same rotation.
      EXPECT_LT(geodesic_distance(rpy_matrix(out), m), 1e-7);
    }
  }
}

TEST(Rotation, PaperDistanceWrapsAndIsZAxisInvariant) {
  const Rpy a{kPi - 0.05, 0.2, -kPi + 0.05};
  const Rpy b{-kPi + 0.05, 0.2, kPi - 0.05};
  EXPECT_NEAR(paper_distance(a, b), std::sqrt(2.0) * 0.1, 1e-12);
  // dist_R(Rz(c) A, Rz(c) B) = dist_R(A, B): yaw is the outermost RPY factor.
  const auto pairs = random_pairs(500, 3);
  for (const CasePair& c : pairs) {
    const Mat3 A = c.start.toRotationMatrix(), B = c.goal.toRotationMatrix();
    const double d = paper_distance(A, B);
    for (double z : {-2.5, 0.3, kPi}) EXPECT_NEAR(paper_distance(rot_z(z) * A, rot_z(z) * B), d, 1e-9);
  }
}

TEST(Rotation, PaperDistanceIsIllConditionedNearPitchLock) {
  // Two rotations 1e-4 rad apart near pitch = 90 deg are far apart by dist_R: the reason the paper
  // variant's query must score candidates by dist_R itself rather than trust a geometric neighbour.
  const Mat3 a = rpy_matrix({0.0, kPi / 2 - 1e-4, 0.0});
  const Mat3 b = Eigen::AngleAxisd(1e-4, Eigen::Vector3d::UnitX()).toRotationMatrix() * a;
  EXPECT_LT(geodesic_distance(a, b), 2e-4);
  EXPECT_GT(paper_distance(a, b), 0.5);
}

TEST(Rotation, GeodesicDistance) {
  const Quat a(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 1, 1).normalized()));
  for (double ang : {0.0, 1e-9, 1e-4, 0.5, 3.0, kPi}) {
    const Quat b = Quat(Eigen::AngleAxisd(ang, Eigen::Vector3d(1, -2, 0.5).normalized())) * a;
    EXPECT_NEAR(geodesic_distance(a, b), ang, 1e-12 + 1e-12 * ang);
  }
  // q and -q are the same rotation.
  EXPECT_NEAR(geodesic_distance(a, Quat(-a.coeffs())), 0.0, 1e-15);
  EXPECT_NEAR(geodesic_distance(a.toRotationMatrix(), rot_x(0.4) * a.toRotationMatrix()), 0.4, 1e-12);
}

}  // namespace
}  // namespace fg::planner
