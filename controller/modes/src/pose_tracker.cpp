#include "fg/modes/pose_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace fg::modes {

bool PoseHistory::add(const PoseSample& s) {
  if (!samples_.empty() && s.utime <= samples_.back().utime) return false;
  samples_.push_back(s);
  while (samples_.size() > capacity_) samples_.pop_front();
  return true;
}

Eigen::Vector3d PoseHistory::mean_com(std::size_t n) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const std::size_t k = std::min(n, samples_.size());
  if (k == 0) return sum;
  for (std::size_t i = samples_.size() - k; i < samples_.size(); ++i) sum += samples_[i].com;
  return sum / static_cast<double>(k);
}

Eigen::Quaterniond PoseHistory::mean_orientation(std::size_t n) const {
  const std::size_t k = std::min(n, samples_.size());
  if (k == 0) return Eigen::Quaterniond::Identity();
  const Eigen::Vector4d ref = samples_.back().orientation.coeffs();
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (std::size_t i = samples_.size() - k; i < samples_.size(); ++i) {
    Eigen::Vector4d c = samples_[i].orientation.coeffs();
    if (c.dot(ref) < 0.0) c = -c;
    sum += c;
  }
  Eigen::Quaterniond q;
  q.coeffs() = sum.normalized();
  return q;
}

const PoseSample* PoseHistory::sample_before(int64_t utime) const {
  for (auto it = samples_.rbegin(); it != samples_.rend(); ++it) {
    if (it->utime <= utime) return &*it;
  }
  return nullptr;
}

Eigen::Vector3d PoseHistory::com_velocity(int64_t span_us) const {
  if (samples_.size() < 3) return Eigen::Vector3d::Zero();
  const int64_t t_end = samples_.back().utime;
  double st = 0.0, stt = 0.0;
  Eigen::Vector3d sp = Eigen::Vector3d::Zero(), stp = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto it = samples_.rbegin(); it != samples_.rend() && t_end - it->utime <= span_us; ++it) {
    const double t = 1e-6 * static_cast<double>(it->utime - t_end);
    st += t;
    stt += t * t;
    sp += it->com;
    stp += t * it->com;
    ++n;
  }
  if (n < 3) return Eigen::Vector3d::Zero();
  const double den = n * stt - st * st;
  if (den <= 1e-12) return Eigen::Vector3d::Zero();
  return (n * stp - st * sp) / den;
}

std::size_t PoseHistory::count_since(int64_t utime) const {
  std::size_t n = 0;
  for (auto it = samples_.rbegin(); it != samples_.rend() && it->utime >= utime; ++it) ++n;
  return n;
}

double PoseHistory::angular_speed(int64_t span_us) const {
  if (samples_.size() < 2 || span_us <= 0) return 0.0;
  const PoseSample& a = samples_.back();
  const PoseSample* b = sample_before(a.utime - span_us);
  if (b == nullptr || b->utime == a.utime) return 0.0;
  return a.orientation.angularDistance(b->orientation) / (1e-6 * static_cast<double>(a.utime - b->utime));
}

double PoseHistory::linear_speed(int64_t span_us) const {
  if (samples_.size() < 2 || span_us <= 0) return 0.0;
  const PoseSample& a = samples_.back();
  const PoseSample* b = sample_before(a.utime - span_us);
  if (b == nullptr || b->utime == a.utime) return 0.0;
  return (a.com - b->com).norm() / (1e-6 * static_cast<double>(a.utime - b->utime));
}

double twist_angle(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d a = axis.normalized();
  const double p = q.vec().dot(a);
  return wrap_pi(2.0 * std::atan2(p, q.w()));
}

double swing_angle(const Eigen::Quaterniond& q, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Quaterniond twist(Eigen::AngleAxisd(twist_angle(q, a), a));
  return (q * twist.inverse()).angularDistance(Eigen::Quaterniond::Identity());
}

Eigen::Vector3d axis_nearest_up(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  int best = 0;
  for (int c = 1; c < 3; ++c) {
    if (std::abs(R(2, c)) > std::abs(R(2, best))) best = c;
  }
  const Eigen::Vector3d a = R.col(best);
  return a.z() < 0.0 ? Eigen::Vector3d(-a) : a;
}

double tilt_from_square(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp(axis_nearest_up(q).z(), -1.0, 1.0));
}

Eigen::Vector2d tilt_about_xy(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d up = axis_nearest_up(q);
  return {std::atan2(-up.y(), up.z()), std::atan2(up.x(), up.z())};
}

double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

double wrap_quarter(double a) {
  const double q = M_PI / 2.0;
  double r = std::fmod(a + q / 2.0, q);
  if (r <= 0.0) r += q;
  return r - q / 2.0;
}

}  // namespace fg::modes
