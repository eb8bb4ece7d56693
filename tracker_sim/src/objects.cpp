// Object catalogue (see objects.hpp).
#include "fg/tracker_sim/objects.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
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

// rgba="r g b a" of the first <material> in a MuJoCo asset include, or a neutral grey.
Eigen::Vector3f material_colour(const std::filesystem::path& xml) {
  std::ifstream in(xml);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::regex re(R"(<material[^>]*\brgba="([0-9.eE+-]+)\s+([0-9.eE+-]+)\s+([0-9.eE+-]+))");
  std::smatch m;
  if (std::regex_search(text, m, re)) {
    return Eigen::Vector3f(std::stof(m[1]), std::stof(m[2]), std::stof(m[3])).cwiseMax(0.0F).cwiseMin(1.0F);
  }
  return {0.7F, 0.7F, 0.7F};
}

}  // namespace

ObjectMesh load_object(const std::string& name, const std::string& asset_dir) {
  const auto& names = object_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::runtime_error("unknown object '" + name + "' (known: cube, sphere, truck, duck, bunny)");
  if (!asset_dir.empty()) {
    // The simulator's asset pipeline (sim_driver make_assets) writes <name>_visual.obj (object frame at the
    // centre of mass, metres), <name>_texture.png when textured, and <name>_assets.xml whose material gives
    // the colour of an untextured object. The same files feed MuJoCo, so geometry and scale match by
    // construction.
    namespace fs = std::filesystem;
    const fs::path dir(asset_dir);
    const fs::path obj = dir / (name + "_visual.obj");
    if (!fs::exists(obj)) throw std::runtime_error("missing mesh for '" + name + "': " + obj.string() + " not found");
    MeshLoadOptions opt;
    const fs::path tex = dir / (name + "_texture.png");
    if (fs::exists(tex)) opt.texture_path = tex.string();
    opt.default_colour = material_colour(dir / (name + "_assets.xml"));
    ObjectMesh m = load_mesh_file(obj.string(), opt);
    m.name = name;
    return m;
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

namespace fg::tracker_sim {

bool colour_term_by_default(const std::string& name) { return name == "cube" || name == "sphere"; }

bool resolve_colour_flag(const std::string& flag, const std::string& object) {
  if (flag == "auto") return colour_term_by_default(object);
  if (flag == "on") return true;
  if (flag == "off") return false;
  throw std::invalid_argument("--colour must be auto, on or off (got '" + flag + "')");
}

}  // namespace fg::tracker_sim
