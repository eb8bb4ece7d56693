// Builds the five objects' assets (meshes, textures, convex pieces, mass properties, MJCF fragments)
// into an output directory. Used by the make_assets command.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fg::assets {

struct AssetSources {
  std::string assimp_models = "/usr/share/assimp/models";  // Debian assimp-testmodels
  std::string bunny_module;    // path of the npm package's index.js ("" = skip the bunny with an error)
};

struct AssetOptions {
  double density = 640.0;      // kg/m^3: 3D-printed PLA at about half infill (the 50 mm cube weighs 80 g)
  int voxels_on_longest = 56;  // voxel grid resolution for mass properties and decomposition
  int max_pieces = 12;
  int max_hull_vertices = 48;
  double max_concavity = 0.01;
};

struct ObjectReport {
  std::string name;
  bool ok = false;
  std::string error;
  nlohmann::json info;  // sizes, mass, inertia, decomposition figures
};

// Writes <out_dir>/<name>_* files for every object; returns one report per object.
std::vector<ObjectReport> build_object_assets(const std::string& out_dir, const AssetSources& sources,
                                              const AssetOptions& options);

}  // namespace fg::assets
