// The entry point the controller uses: the Model Q's mode executor (see model_q_executor.hpp) built from
// one configuration struct (object model + gait parameters).
#pragma once

#include <memory>
#include <string>

#include "fg/modes/mode_executor.hpp"
#include "fg/modes/model_q_executor.hpp"

namespace fg::modes {

struct ModelQModesConfig {
  ObjectModel object;
  GaitConfig gait;
};

// A-priori object model by name (cube, sphere, truck, duck, bunny): yaw symmetry of the gripped faces.
// The centre of mass is the object frame's origin unless the caller sets it from the CAD model.
ObjectModel object_model_for(const std::string& name);

// Gait parameters that suit each object: which pair takes it first, and the pinch-axle heights of its
// canonical grasp (the scenes place every object with its centre of mass about 4 mm under the full-pinch
// axle; the cube's axle was measured, the others follow from their placements). Unknown names get the
// cube's.
GaitConfig gait_for(const std::string& name);
// object_model_for + gait_for.
ModelQModesConfig model_q_config_for(const std::string& name);

std::unique_ptr<ModeExecutor> make_model_q_executor(const ModelQModesConfig& config);

}  // namespace fg::modes
