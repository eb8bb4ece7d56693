// Smoothing of the tracker's 60 Hz pose estimates for the gaits: a short history of the object's centre
// of mass and orientation, from which the executor takes windowed means (noise of +-1.5 mm / 2 deg per
// frame averages down) and a finite-difference speed (to tell when a swing has come to rest).
// Hand-written because it is a 30-line ring buffer; nothing in Eigen or OpenCV does exactly this.
#pragma once

#include <cstdint>
#include <deque>

#include <Eigen/Geometry>

namespace fg::modes {

struct PoseSample {
  int64_t utime = 0;                               // capture time, us
  Eigen::Vector3d com = Eigen::Vector3d::Zero();   // centre of mass, hand frame, m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

class PoseHistory {
 public:
  explicit PoseHistory(std::size_t capacity = 90) : capacity_(capacity) {}

  void clear() { samples_.clear(); }
  // Adds a sample if its capture time is newer than the last one; returns whether it was added.
  bool add(const PoseSample& s);
  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  const PoseSample& latest() const { return samples_.back(); }

  // Mean over the newest n samples (fewer if not available). Orientation: normalised, sign-aligned sum.
  Eigen::Vector3d mean_com(std::size_t n) const;
  Eigen::Quaterniond mean_orientation(std::size_t n) const;
  // Largest angular and linear speed seen between samples `span_us` apart over the newest window of
  // `window_us` (rad/s, m/s); 0 when the history is too short.
  double angular_speed(int64_t span_us) const;
  double linear_speed(int64_t span_us) const;
  int64_t newest_utime() const { return samples_.empty() ? 0 : samples_.back().utime; }
  // Centre-of-mass velocity (m/s) by a least-squares line through the samples of the newest `span_us`
  // (at least 3 samples; zero otherwise).
  Eigen::Vector3d com_velocity(int64_t span_us) const;
  // Number of samples captured at or after `utime`.
  std::size_t count_since(int64_t utime) const;

 private:
  const PoseSample* sample_before(int64_t utime) const;
  std::size_t capacity_;
  std::deque<PoseSample> samples_;
};

// Signed angle (rad, in (-pi, pi]) of the twist of rotation q about the unit axis a (swing-twist
// decomposition): for q = Rz(a) the twist about z is a.
double twist_angle(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis);
// Angle (rad, >= 0) of what is left of rotation q once its twist about the unit axis a is taken out (the
// swing): 0 for any rotation about a.
double swing_angle(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis);
// How far an object is from sitting square: the object axis (either sign) nearest to hand z, as a
// hand-frame unit vector with z >= 0; its angle from hand z; and that tilt split into the rotations
// about hand x and hand y that carry hand z onto it.
Eigen::Vector3d axis_nearest_up(const Eigen::Quaterniond& q);
double tilt_from_square(const Eigen::Quaterniond& q);
Eigen::Vector2d tilt_about_xy(const Eigen::Quaterniond& q);
// Wraps an angle to (-pi, pi].
double wrap_pi(double a);
// Wraps an angle to (-pi/4, pi/4] (the residual of a cube's yaw w.r.t. a square grasp).
double wrap_quarter(double a);

}  // namespace fg::modes
