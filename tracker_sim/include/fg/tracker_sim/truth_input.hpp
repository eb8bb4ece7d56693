// Turns a received sim_truth_t into what the synthetic camera renders, checking what the common validator
// does not: the object's name, supported geom types, sizes and a pose the camera can see.
#pragma once

#include "fg/tracker_sim/synthetic_camera.hpp"
#include "fglcm/sim_truth_t.hpp"

#include <optional>
#include <string>

namespace fg::tracker_sim {

struct TruthConversion {
  SceneTruth scene;
  int skipped_geoms = 0;  // geoms of a type the renderer does not draw (planes, meshes): left out
};

// nullopt and *why set when the message cannot be rendered: another object than expected_object, non-finite
// or non-unit values, out-of-range sizes, object off camera.
std::optional<TruthConversion> convert_truth(const fglcm::sim_truth_t& msg, const std::string& expected_object,
                                             const SyntheticD415& camera, std::string* why);

}  // namespace fg::tracker_sim
