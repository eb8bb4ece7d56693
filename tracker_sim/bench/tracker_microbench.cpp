// Google Benchmark figures for the per-frame costs: the synthetic camera's render of the tracker's read-out
// region, the tracker's estimate, and both together (the figure issue 6 bounds at 3 ms mean), per object.
// Uses the simulator's generated assets when they are built, the built-in objects otherwise.
#include "fg/tracker_sim/eval_scene.hpp"
#include "fg/tracker_sim/objects.hpp"
#include "fg/tracker_sim/synthetic_camera.hpp"
#include "fg/tracker_sim/tracker.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace {

using namespace fg::tracker_sim;

ObjectMesh mesh_for(const std::string& name) {
  const std::string dir = FG_TRACKER_ASSET_DIR;
  return load_object(name, std::filesystem::exists(dir + "/objects.json") ? dir : std::string());
}

struct Rig {
  explicit Rig(const std::string& name)
      : mesh(mesh_for(name)),
        T_H_C(camera_pose_in_hand(CameraPlacement{})),
        camera(mesh, D415Config{}, T_H_C, 1),
        tracker(mesh, camera.intrinsics(), T_H_C),
        motion(1, mesh.bounding_radius()) {
    tracker.initialize(motion.at(0).object_pose_H);
    for (int k = 0; k < 5; ++k) step();  // lock on
  }
  void step() {
    camera.capture(motion.at(frame), tracker.requested_roi(), image);
    tracker.update(image);
    ++frame;
  }
  ObjectMesh mesh;
  Eigen::Isometry3d T_H_C;
  SyntheticD415 camera;
  PoseTracker tracker;
  ScriptedMotion motion;
  RgbdFrame image;
  int frame = 0;
};

const char* kObjects[] = {"cube", "sphere", "truck", "duck", "bunny"};

void BM_RenderAndEstimate(benchmark::State& state) {
  Rig rig(kObjects[state.range(0)]);
  for (auto _ : state) rig.step();
  state.SetLabel(kObjects[state.range(0)]);
}
BENCHMARK(BM_RenderAndEstimate)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

void BM_RenderOnly(benchmark::State& state) {
  Rig rig(kObjects[state.range(0)]);
  const cv::Rect roi = rig.tracker.requested_roi();
  const SceneTruth scene = rig.motion.at(rig.frame);
  for (auto _ : state) rig.camera.capture(scene, roi, rig.image);
  state.SetLabel(kObjects[state.range(0)]);
}
BENCHMARK(BM_RenderOnly)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

void BM_FullFrameRender(benchmark::State& state) {
  // A whole 640 x 480 frame (sample PNGs), not on the per-frame path.
  Rig rig("cube");
  const SceneTruth scene = rig.motion.at(0);
  for (auto _ : state) rig.camera.capture(scene, rig.camera.intrinsics().full(), rig.image);
}
BENCHMARK(BM_FullFrameRender)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
