// Object catalogue (see objects.hpp).
#include "fg/tracker_sim/objects.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace fg::tracker_sim {

const std::vector<std::string>& object_names() {
  static const std::vector<std::string> names = {"cube", "sphere", "truck", "duck", "bunny"};
  return names;
}

namespace {

// Debian package locations of the raw models (assimp-testmodels), used only without an asset directory.
const char* package_model(const std::string& name) {
  if (name == "truck") return "/usr/share/assimp/models/glTF/CesiumMilkTruck/CesiumMilkTruck.gltf";
  if (name == "duck") return "/usr/share/assimp/models/Collada/duck.dae";
  return nullptr;
}

}  // namespace

ObjectMesh load_object(const std::string& name, const std::string& asset_dir) {
  const auto& names = object_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::runtime_error("unknown object '" + name + "' (known: cube, sphere, truck, duck, bunny)");
  if (!asset_dir.empty()) {
    namespace fs = std::filesystem;
    const char* exts[] = {".obj", ".gltf", ".glb", ".dae", ".ply", ".stl"};
    for (const fs::path& dir : {fs::path(asset_dir) / name, fs::path(asset_dir)}) {
      for (const char* ext : exts) {
        const fs::path p = dir / (name + ext);
        if (fs::exists(p)) {
          MeshLoadOptions opt;
          opt.normalise_to_size_m = 0.0;  // the simulator's asset is already in metres, body frame
          ObjectMesh m = load_mesh_file(p.string(), opt);
          m.name = name;
          m.closed = false;
          return m;
        }
      }
    }
    throw std::runtime_error("missing mesh for '" + name + "' in asset directory " + asset_dir);
  }
  if (name == "cube") return make_lettered_cube(0.05);
  if (name == "sphere") return make_patterned_sphere(0.03);
  const char* path = package_model(name);
  if (path == nullptr || !std::filesystem::exists(path))
    throw std::runtime_error("missing mesh for '" + name + "': no asset directory given and no packaged model");
  MeshLoadOptions opt;
  opt.normalise_to_size_m = 0.06;
  ObjectMesh m = load_mesh_file(path, opt);
  m.name = name;
  return m;
}

}  // namespace fg::tracker_sim
