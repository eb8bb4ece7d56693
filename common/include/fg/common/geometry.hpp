// Conversions between message quaternion arrays (w x y z) and Eigen, and small rotation helpers.
#pragma once

#include <Eigen/Geometry>

namespace fg {

inline Eigen::Quaterniond quat_from_wxyz(const double q[4]) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}
inline void quat_to_wxyz(const Eigen::Quaterniond& q, double out[4]) {
  const Eigen::Quaterniond n = q.normalized();
  out[0] = n.w();
  out[1] = n.x();
  out[2] = n.y();
  out[3] = n.z();
}
inline Eigen::Vector3d vec_from(const double v[3]) { return Eigen::Vector3d(v[0], v[1], v[2]); }
inline void vec_to(const Eigen::Vector3d& v, double out[3]) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}
// Rotation about a hand-frame axis by angle (rad).
inline Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
// Geodesic angle between two rotations, rad in [0, pi].
inline double geodesic_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

}  // namespace fg
