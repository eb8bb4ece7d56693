#include "fg/planner/rotation.hpp"

#include <cmath>

namespace fg::planner {

double wrap_angle(double a) {
  if (a > -kPi && a <= kPi) return a;
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

Mat3 rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

Mat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

Quat quat_x(double a) { return Quat(std::cos(0.5 * a), std::sin(0.5 * a), 0.0, 0.0); }
Quat quat_z(double a) { return Quat(std::cos(0.5 * a), 0.0, 0.0, std::sin(0.5 * a)); }

Rpy rpy_from_matrix(const Mat3& r) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p, R(0,0) = cos y cos p, R(1,0) = sin y cos p,
  // R(2,1) = cos p sin r, R(2,2) = cos p cos r.
  Rpy out;
  const double cp = std::hypot(r(0, 0), r(1, 0));
  out.pitch = std::atan2(-r(2, 0), cp);
  if (cp < kGimbalLockCos) {
    // With roll = 0: R(0,1) = -sin y, R(1,1) = cos y, whatever the sign of pitch.
    out.roll = 0.0;
    out.yaw = std::atan2(-r(0, 1), r(1, 1));
  } else {
    out.roll = std::atan2(r(2, 1), r(2, 2));
    out.yaw = std::atan2(r(1, 0), r(0, 0));
  }
  return out;
}

double paper_distance_sq(const Rpy& a, const Rpy& b) {
  const double dr = wrap_angle(a.roll - b.roll);
  const double dp = a.pitch - b.pitch;  // both in [-pi/2, pi/2]: no wrap needed
  const double dy = wrap_angle(a.yaw - b.yaw);
  return dr * dr + dp * dp + dy * dy;
}

double paper_distance(const Rpy& a, const Rpy& b) { return std::sqrt(paper_distance_sq(a, b)); }

double paper_distance(const Mat3& a, const Mat3& b) {
  return paper_distance(rpy_from_matrix(a), rpy_from_matrix(b));
}

double paper_distance(const Quat& a, const Quat& b) {
  return paper_distance(a.normalized().toRotationMatrix(), b.normalized().toRotationMatrix());
}

double geodesic_distance(const Quat& a, const Quat& b) {
  // 2 atan2(|v|, |w|) of the relative quaternion: accurate for small and large angles alike
  // (acos of the dot product loses half the digits near 0).
  const Quat rel = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(rel.vec().norm(), std::abs(rel.w()));
}

double geodesic_distance(const Mat3& a, const Mat3& b) { return geodesic_distance(Quat(a), Quat(b)); }

double total_rotation(const ZxzAngles& a) { return std::abs(a.psi) + std::abs(a.theta) + std::abs(a.phi); }

Quat apply_zxz(const ZxzAngles& a, const Quat& start) {
  return quat_z(a.phi) * quat_x(a.theta) * quat_z(a.psi) * start;
}

Mat3 apply_zxz(const ZxzAngles& a, const Mat3& start) {
  return rot_z(a.phi) * rot_x(a.theta) * rot_z(a.psi) * start;
}

}  // namespace fg::planner
