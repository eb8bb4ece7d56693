// Rotations about the hand frame's axes, the paper's roll/pitch/yaw distance dist_R and the geodesic
// angle.
//
// Conventions (used by every planner in this library):
// - A plan (psi, theta, phi) means R_goal = Rz(phi) * Rx(theta) * Rz(psi) * R_start: three rotations about
//   the HAND frame's z, x, z axes (extrinsic, left-multiplication), executed psi first.
// - Roll/pitch/yaw are extrinsic X-Y-Z angles, R = Rz(yaw) * Ry(pitch) * Rx(roll), with pitch in
//   [-pi/2, pi/2] and roll, yaw in (-pi, pi]. Yaw is the outermost factor, so left-multiplying by Rz(a)
//   adds a to yaw and leaves roll and pitch alone: the goal's z-manifold {Rz(a) R_g} is the line
//   (roll_g, pitch_g, yaw_g + a) in RPY, and dist_R(Rz(a) A, Rz(a) B) = dist_R(A, B).
// - At gimbal lock (cos(pitch) < kGimbalLockCos) roll and yaw are not separable; the extraction then
//   sets roll = 0 and puts the whole rotation about z into yaw, so a rotation always has one RPY triple.
// - dist_R (paper_distance) = || (wrap(d_roll), d_pitch, wrap(d_yaw)) ||_2 with wrap to (-pi, pi]. It is
//   the paper's metric, not a metric on SO(3): near pitch = +-pi/2 two close rotations can be far apart
//   in it. The geodesic angle (geodesic_distance) is the true angle of R_a^T R_b in [0, pi].
#pragma once

#include <Eigen/Geometry>

namespace fg::planner {

using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;

// cos(pitch) below which roll and yaw are treated as one z rotation (see the file comment).
inline constexpr double kGimbalLockCos = 1e-9;

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

Mat3 rot_x(double a);
Mat3 rot_z(double a);
Quat quat_x(double a);
Quat quat_z(double a);

struct Rpy {
  double roll = 0.0;   // about x, rad
  double pitch = 0.0;  // about y, rad
  double yaw = 0.0;    // about z, rad
};

Rpy rpy_from_matrix(const Mat3& r);

// The paper's dist_R and its square.
double paper_distance_sq(const Rpy& a, const Rpy& b);
double paper_distance(const Rpy& a, const Rpy& b);
double paper_distance(const Mat3& a, const Mat3& b);
double paper_distance(const Quat& a, const Quat& b);

// Angle of the relative rotation, rad in [0, pi]. Inputs need not be normalised.
double geodesic_distance(const Quat& a, const Quat& b);
double geodesic_distance(const Mat3& a, const Mat3& b);

// The three modal rotations of a plan.
struct ZxzAngles {
  double psi = 0.0;    // first rotation about the hand z axis, rad
  double theta = 0.0;  // rotation about the hand x axis, rad
  double phi = 0.0;    // second rotation about the hand z axis, rad
};

// |psi| + |theta| + |phi|, rad.
double total_rotation(const ZxzAngles& a);

// Rz(phi) Rx(theta) Rz(psi) * start.
Quat apply_zxz(const ZxzAngles& a, const Quat& start);
Mat3 apply_zxz(const ZxzAngles& a, const Mat3& start);

}  // namespace fg::planner
