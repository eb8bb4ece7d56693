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

// Whether the tracker's photometric term should be used for this object by default: only where the shape
// alone leaves the pose ambiguous (the cube's 24 turns, the sphere's every rotation). For the truck, the
// duck and the bunny the depth term alone fixes the pose, and the photometric term pulled the estimate off
// about the hand's z where the fingers grip them: tracker_replay on stack runs of the duck yawing measured
// 2.1-2.7 deg mean error with it and 0.24-0.26 without (truck 0.33-0.51 against 0.19-0.26, bunny
// 0.39-0.57 against 0.17-0.19). Why is not fully established: cutting colour residuals above 30 levels
// (the black fingers, the rims) took the duck's to 1.1 deg but tripled the cube's. Without the term the
// cube lost its track in each of 3 runs and the sphere's spin went unseen.
bool colour_term_by_default(const std::string& name);

// The photometric term for a tool's --colour flag: "auto" (colour_term_by_default), "on" or "off". Throws
// std::invalid_argument naming the flag on any other value.
bool resolve_colour_flag(const std::string& flag, const std::string& object);

}  // namespace fg::tracker_sim
