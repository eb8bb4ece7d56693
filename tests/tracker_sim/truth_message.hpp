// Test helper: a sim_truth_t carrying a scripted scene, as sim_driver would publish it.
#pragma once

#include "fg/common/health.hpp"
#include "fg/tracker_sim/synthetic_camera.hpp"
#include "fglcm/sim_truth_t.hpp"

#include <string>

namespace fg::tracker_sim::testing {

inline fglcm::sim_truth_t truth_message(const SceneTruth& scene, const std::string& object, int64_t utime,
                                        int64_t step) {
  fglcm::sim_truth_t m{};
  m.utime = utime;
  m.step = step;
  fg::set_text(m.object_name, static_cast<int>(sizeof(m.object_name)), object);
  auto put_pose = [](const Eigen::Isometry3d& T, double* p, double* q) {
    const Eigen::Quaterniond r(T.linear());
    for (int i = 0; i < 3; ++i) p[i] = T.translation()[i];
    q[0] = r.w();
    q[1] = r.x();
    q[2] = r.y();
    q[3] = r.z();
  };
  put_pose(scene.object_pose_H, m.object_position, m.object_orientation);
  m.num_geoms = static_cast<int32_t>(scene.occluders.size());
  for (size_t g = 0; g < scene.occluders.size(); ++g) {
    const Occluder& o = scene.occluders[g];
    m.geom_type[g] = static_cast<int8_t>(o.type);
    for (int i = 0; i < 3; ++i) m.geom_size[g][i] = o.size[i];
    put_pose(o.pose_H, m.geom_position[g], m.geom_orientation[g]);
    m.geom_group[g] = g == 0 ? fglcm::sim_truth_t::GROUP_PALM : fglcm::sim_truth_t::GROUP_FINGER;
  }
  m.realtime_factor = 1.0;
  return m;
}

}  // namespace fg::tracker_sim::testing
