// Gait parameters from a JSON file: every GaitConfig field is a key (its name), so a run's gait can be
// changed without a rebuild. Errors (missing file, bad JSON, unknown key, wrong type) throw
// fg::ConfigError with the file and key named.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "fg/common/config.hpp"
#include "fg/modes/model_q_executor.hpp"

namespace fg::modes {

// Adds every field of *g to the binder under its own name.
void bind_gait(fg::ConfigBinder& b, GaitConfig* g);
// base with the file's keys applied.
GaitConfig load_gait_overrides(const std::string& path, const GaitConfig& base);
// Every field of the gait, for logs and results.
nlohmann::json gait_to_json(const GaitConfig& g);

}  // namespace fg::modes
