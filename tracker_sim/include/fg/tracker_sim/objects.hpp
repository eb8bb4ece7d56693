// The object catalogue: resolves an object name (cube, sphere, truck, duck, bunny) to its mesh.
#pragma once

#include "fg/tracker_sim/mesh.hpp"

#include <string>
#include <vector>

namespace fg::tracker_sim {

// Names the tracker knows.
const std::vector<std::string>& object_names();

// Loads the named object's mesh. With a non-empty asset_dir the simulator's asset files there are the single
// source of geometry (metres, body frame, as the simulator uses them); without one the built-in fallbacks are
// used: procedural cube (5 cm, lettered) and sphere (6 cm), and the Debian assimp-testmodels truck and duck
// normalised to 6 cm. Throws std::runtime_error with a clear message when the mesh is missing or unusable.
ObjectMesh load_object(const std::string& name, const std::string& asset_dir);

}  // namespace fg::tracker_sim
