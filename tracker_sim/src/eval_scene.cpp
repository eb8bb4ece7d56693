// Scripted motion and occluding fingers for tracker_eval and the tests.
#include "fg/tracker_sim/eval_scene.hpp"

#include <cmath>
#include <random>

namespace fg::tracker_sim {

namespace {

Occluder capsule_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, const Eigen::Vector3f& c) {
  Occluder o;
  o.type = GeomType::kCapsule;
  const Eigen::Vector3d d = b - a;
  o.size = Eigen::Vector3d(radius, 0.5 * d.norm(), 0.0);
  o.pose_H = Eigen::Isometry3d::Identity();
  o.pose_H.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d.normalized()).toRotationMatrix();
  o.pose_H.translation() = 0.5 * (a + b);
  o.colour = c;
  return o;
}

}  // namespace

ScriptedMotion::ScriptedMotion(uint64_t seed, double object_radius_m, MotionConfig cfg)
    : cfg_(cfg), radius_(object_radius_m) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(gen), u(gen), u(gen), u(gen));
  if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
  R0_ = q.normalized().toRotationMatrix();
  phase_ = Eigen::Vector3d(u(gen), u(gen), u(gen)) * M_PI;
}

SceneTruth ScriptedMotion::at(int64_t frame) const {
  const double t = static_cast<double>(frame) / cfg_.frame_rate_hz;
  static const Eigen::Vector3d axes[5] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                          Eigen::Vector3d(1, 1, 1).normalized(),
                                          Eigen::Vector3d(1, -1, 0.5).normalized()};
  // Orientation: completed turns of earlier segments, then the current segment's smooth 0..2pi profile.
  Eigen::Matrix3d R = R0_;
  const auto seg = static_cast<int64_t>(std::floor(t / cfg_.segment_s));
  const double tau = t / cfg_.segment_s - static_cast<double>(seg);
  const double angle = 2 * M_PI * (tau - std::sin(2 * M_PI * tau) / (2 * M_PI));
  R = Eigen::AngleAxisd(angle, axes[seg % 5]).toRotationMatrix() * R;
  SceneTruth truth;
  truth.object_pose_H.linear() = R;
  const Eigen::Vector3d wander(std::sin(0.7 * t + phase_[0]), std::sin(0.53 * t + phase_[1]),
                               std::sin(0.41 * t + phase_[2]));
  const Eigen::Vector3d c = cfg_.centre_H + cfg_.wander_m * wander;
  truth.object_pose_H.translation() = c;

  // Hand: palm box, four two-link fingers reaching to the object's sides.
  const Eigen::Vector3f finger_colour(0.16F, 0.16F, 0.18F);
  const Eigen::Vector3f pad_colour(0.55F, 0.35F, 0.25F);
  Occluder palm;
  palm.type = GeomType::kBox;
  palm.size = Eigen::Vector3d(0.05, 0.05, 0.008);
  palm.pose_H.translation() = Eigen::Vector3d(0, 0, 0.008);
  palm.colour = Eigen::Vector3f(0.30F, 0.30F, 0.33F);
  truth.occluders.push_back(palm);
  // The rotary pair sweeps across the camera's side (the camera sits at azimuth ~35 deg), so a finger passes
  // in front of the object regularly.
  const double yaw =
      (cfg_.palm_yaw_mean_deg + cfg_.palm_yaw_amplitude_deg * std::sin(0.3 * t + phase_[1])) * M_PI / 180.0;
  const double angles[4] = {yaw, yaw + M_PI, M_PI / 2, -M_PI / 2};
  const double base_r[4] = {0.022, 0.022, 0.038, 0.038};
  for (int f = 0; f < 4; ++f) {
    const double a = angles[f];
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0);
    const double squeeze = 0.003 * std::sin(1.1 * t + f);
    const Eigen::Vector3d base = base_r[f] * dir + Eigen::Vector3d(0, 0, -0.012);
    const Eigen::Vector3d tip = c + (0.75 * radius_ + 0.01 + squeeze) * dir + Eigen::Vector3d(0, 0, 0.004 * f - 0.006);
    const Eigen::Vector3d knuckle = 0.5 * (base + tip) + 0.022 * dir;
    truth.occluders.push_back(capsule_between(base, knuckle, 0.009, finger_colour));
    truth.occluders.push_back(capsule_between(knuckle, tip, 0.0095, finger_colour));
    Occluder pad;
    pad.type = GeomType::kSphere;
    pad.size = Eigen::Vector3d(0.011, 0, 0);
    pad.pose_H.translation() = tip;
    pad.colour = pad_colour;
    truth.occluders.push_back(pad);
  }
  return truth;
}

std::optional<std::string> check_scene(const SceneTruth& truth, const SyntheticD415& camera) {
  const Eigen::Isometry3d& T = truth.object_pose_H;
  if (!T.matrix().allFinite()) return std::string("object pose is not finite");
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() <= 0)
    return std::string("object orientation is not a rotation");
  for (const auto& o : truth.occluders) {
    if (!o.pose_H.matrix().allFinite() || !o.size.allFinite()) return std::string("occluder pose/size not finite");
    if (o.size.minCoeff() < 0 || o.size.maxCoeff() > 1.0) return std::string("occluder size outside 0..1 m");
  }
  if (!camera.object_in_view(T)) return std::string("object is off camera");
  return std::nullopt;
}

}  // namespace fg::tracker_sim
