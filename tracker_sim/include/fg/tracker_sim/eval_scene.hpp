// Scripted ground truth for tracker evaluation: the object turns about every axis of the hand frame in turn
// (x, y, z, then two oblique axes) with smooth accelerations and a small translation wander, while four
// Model Q-like fingers (two capsules each) and the palm stay around it and occlude it.
#pragma once

#include "fg/tracker_sim/synthetic_camera.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>

namespace fg::tracker_sim {

struct MotionConfig {
  double frame_rate_hz = 60.0;
  double segment_s = 10.0;          // one full turn per segment
  double wander_m = 0.004;          // translation wander amplitude, m
  Eigen::Vector3d centre_H{0.0, 0.0, -0.10};
  double palm_yaw_mean_deg = 30.0;
  double palm_yaw_amplitude_deg = 45.0;
};

class ScriptedMotion {
 public:
  ScriptedMotion(uint64_t seed, double object_radius_m, MotionConfig cfg = {});
  // Scene at frame k (object pose and the hand's occluding geoms).
  [[nodiscard]] SceneTruth at(int64_t frame) const;
  [[nodiscard]] const MotionConfig& config() const { return cfg_; }

 private:
  MotionConfig cfg_;
  double radius_;
  Eigen::Matrix3d R0_;
  Eigen::Vector3d phase_;
};

// Why a truth scene cannot be rendered (non-finite or non-rigid poses, object off camera), or nullopt if fine.
std::optional<std::string> check_scene(const SceneTruth& truth, const SyntheticD415& camera);

}  // namespace fg::tracker_sim
