#include "fg/modes/model_q_modes.hpp"

namespace fg::modes {

ObjectModel object_model_for(const std::string& name) {
  ObjectModel m;
  m.name = name;
  m.yaw_period = name == "cube" ? M_PI / 2.0 : 0.0;
  return m;
}

std::unique_ptr<ModeExecutor> make_model_q_executor(const ModelQModesConfig& config) {
  return std::make_unique<ModelQExecutor>(config.object, config.gait);
}

}  // namespace fg::modes
