// sim_truth_t -> SceneTruth (see truth_input.hpp).
#include "fg/tracker_sim/truth_input.hpp"

#include "fg/common/health.hpp"
#include "fg/common/validate.hpp"
#include "fg/tracker_sim/eval_scene.hpp"

#include <cmath>

namespace fg::tracker_sim {

namespace {

Eigen::Isometry3d pose_from(const double p[3], const double q[4]) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

}  // namespace

std::optional<TruthConversion> convert_truth(const fglcm::sim_truth_t& msg, const std::string& expected_object,
                                             const SyntheticD415& camera, std::string* why) {
  std::string reason;
  if (!fg::validate(msg, &reason)) {
    *why = reason;
    return std::nullopt;
  }
  const std::string name = fg::get_text(msg.object_name, static_cast<int>(sizeof(msg.object_name)));
  if (name != expected_object) {
    *why = "truth is for object '" + name + "' but this tracker renders '" + expected_object + "'";
    return std::nullopt;
  }
  TruthConversion out;
  out.scene.object_pose_H = pose_from(msg.object_position, msg.object_orientation);
  for (int g = 0; g < msg.num_geoms; ++g) {
    const int type = msg.geom_type[g];
    if (type != static_cast<int>(GeomType::kSphere) && type != static_cast<int>(GeomType::kCapsule) &&
        type != static_cast<int>(GeomType::kCylinder) && type != static_cast<int>(GeomType::kBox)) {
      ++out.skipped_geoms;
      continue;
    }
    Occluder o;
    o.type = static_cast<GeomType>(type);
    o.size = Eigen::Vector3d(msg.geom_size[g][0], msg.geom_size[g][1], msg.geom_size[g][2]);
    if (o.size.minCoeff() < 0 || o.size.maxCoeff() > 1.0) {
      *why = "geom " + std::to_string(g) + " size outside 0..1 m";
      return std::nullopt;
    }
    o.pose_H = pose_from(msg.geom_position[g], msg.geom_orientation[g]);
    switch (msg.geom_group[g]) {
      case fglcm::sim_truth_t::GROUP_PALM: o.colour = Eigen::Vector3f(0.30F, 0.30F, 0.33F); break;
      case fglcm::sim_truth_t::GROUP_FINGER: o.colour = Eigen::Vector3f(0.16F, 0.16F, 0.18F); break;
      default: o.colour = Eigen::Vector3f(0.55F, 0.55F, 0.60F); break;
    }
    out.scene.occluders.push_back(o);
  }
  if (const auto problem = check_scene(out.scene, camera)) {
    *why = *problem;
    return std::nullopt;
  }
  return out;
}

}  // namespace fg::tracker_sim
