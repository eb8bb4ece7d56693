// make_assets: builds everything the simulated scenes need that is not source: the lettered cube and
// sphere textures and meshes, the truck (glTF) and duck (COLLADA) from Debian's assimp-testmodels and
// the Stanford bunny from the npm package `bunny`, each scaled to hand size, with mass properties and a
// convex decomposition; and copies the scene files next to them. Output: <out>/scene_*.xml,
// <out>/model_q.xml, <out>/assets/*. Prints one line of figures per object.
// Exit codes: 0 all objects built (optional ones may be missing), 1 an object failed, 2 bad flags/I-O.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/assets/object_assets.hpp"

namespace {

namespace fs = std::filesystem;

int do_main(int argc, char** argv) {
  CLI::App app{"Builds the generated simulation assets (meshes, textures, convex pieces, scenes)"};
  std::string out_dir, models_src;
  fg::assets::AssetSources src;
  fg::assets::AssetOptions opt;
  std::vector<std::string> optional;
  app.add_option("--out", out_dir, "output directory (the build tree's models/)")->required();
  app.add_option("--models-src", models_src, "source models/ directory whose *.xml are copied")->required();
  app.add_option("--assimp-models", src.assimp_models, "Debian assimp-testmodels directory");
  app.add_option("--bunny-module", src.bunny_module, "index.js of the npm package bunny");
  app.add_option("--density", opt.density, "object density, kg/m^3")->check(CLI::Range(50.0, 5000.0));
  app.add_option("--voxels", opt.voxels_on_longest, "voxels along an object's longest side")
      ->check(CLI::Range(16, 200));
  app.add_option("--max-pieces", opt.max_pieces, "most convex pieces per object")->check(CLI::Range(1, 64));
  app.add_option("--max-hull-vertices", opt.max_hull_vertices, "most vertices per convex piece")
      ->check(CLI::Range(8, 256));
  app.add_option("--optional", optional, "objects whose failure only warns (e.g. bunny when offline)");
  CLI11_PARSE(app, argc, argv);

  try {
    const fs::path out(out_dir);
    fs::create_directories(out / "assets");
    int copied = 0;
    for (const auto& e : fs::directory_iterator(models_src)) {
      if (e.path().extension() == ".xml") {
        fs::copy_file(e.path(), out / e.path().filename(), fs::copy_options::overwrite_existing);
        ++copied;
      }
    }
    if (copied == 0) {
      std::fprintf(stderr, "make_assets: no .xml in %s\n", models_src.c_str());
      return 2;
    }
    const auto reports = fg::assets::build_object_assets((out / "assets").string(), src, opt);
    nlohmann::json all = nlohmann::json::object();
    const std::set<std::string> opt_set(optional.begin(), optional.end());
    int failed = 0;
    for (const auto& r : reports) {
      if (!r.ok) {
        const bool soft = opt_set.count(r.name) > 0;
        std::fprintf(stderr, "make_assets: %s %s: %s\n", soft ? "WARNING" : "ERROR", r.name.c_str(), r.error.c_str());
        if (!soft) ++failed;
        all[r.name] = {{"ok", false}, {"error", r.error}};
        continue;
      }
      all[r.name] = r.info;
      all[r.name]["ok"] = true;
      const auto& i = r.info;
      std::printf("object=%s mass_g=%.1f size_mm=%.1fx%.1fx%.1f pieces=%d", r.name.c_str(),
                  i["mass_kg"].get<double>() * 1e3, i["size_m"][0].get<double>() * 1e3,
                  i["size_m"][1].get<double>() * 1e3, i["size_m"][2].get<double>() * 1e3, i["pieces"].get<int>());
      if (i.contains("pieces_false_volume")) {
        std::printf(" false_volume_single_hull=%.3f false_volume_pieces=%.3f missing_volume=%.3f build_s=%.2f",
                    i["single_hull_false_volume"].get<double>(), i["pieces_false_volume"].get<double>(),
                    i["pieces_missing_volume"].get<double>(), i["build_seconds"].get<double>());
      }
      std::printf("\n");
    }
    std::ofstream j(out / "assets" / "objects.json");
    j << all.dump(2) << "\n";
    if (!j) {
      std::fprintf(stderr, "make_assets: cannot write objects.json\n");
      return 2;
    }
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_assets: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("make_assets", do_main, argc, argv, 1); }
