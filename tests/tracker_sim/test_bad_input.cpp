// Bad input is rejected with a clear message: NaN or non-rigid truth, a pose off camera, missing or broken
// meshes, frames of the wrong size.
#include "fg/tracker_sim/eval_scene.hpp"
#include "fg/tracker_sim/objects.hpp"
#include "fg/tracker_sim/synthetic_camera.hpp"
#include "fg/tracker_sim/tracker.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace fg::tracker_sim {
namespace {

SyntheticD415 make_camera() {
  return SyntheticD415(make_lettered_cube(0.05), D415Config{}, camera_pose_in_hand(CameraPlacement{}), 1);
}

TEST(BadInput, SceneChecksNameTheProblem) {
  const SyntheticD415 cam = make_camera();
  SceneTruth ok = ScriptedMotion(1, 0.043).at(0);
  EXPECT_FALSE(check_scene(ok, cam).has_value());

  SceneTruth nan_pose = ok;
  nan_pose.object_pose_H.translation().y() = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(check_scene(nan_pose, cam).has_value());
  EXPECT_NE(check_scene(nan_pose, cam)->find("not finite"), std::string::npos);

  SceneTruth sheared = ok;
  sheared.object_pose_H.linear()(0, 1) += 0.3;
  ASSERT_TRUE(check_scene(sheared, cam).has_value());
  EXPECT_NE(check_scene(sheared, cam)->find("not a rotation"), std::string::npos);

  SceneTruth off = ok;
  off.object_pose_H.translation() = Eigen::Vector3d(0, 0, 2.0);  // behind/above the hand, out of view
  ASSERT_TRUE(check_scene(off, cam).has_value());
  EXPECT_NE(check_scene(off, cam)->find("off camera"), std::string::npos);

  SceneTruth bad_geom = ok;
  bad_geom.occluders[0].size.x() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(check_scene(bad_geom, cam).has_value());
}

TEST(BadInput, CaptureRefusesANonRigidPose) {
  SyntheticD415 cam = make_camera();
  SceneTruth t = ScriptedMotion(1, 0.043).at(0);
  t.object_pose_H.linear() *= 2.0;
  RgbdFrame frame;
  EXPECT_THROW(cam.capture(t, cam.intrinsics().full(), frame), std::invalid_argument);
}

TEST(BadInput, MissingOrBrokenMeshes) {
  EXPECT_THROW(load_object("teapot", ""), std::runtime_error);
  const std::filesystem::path empty_dir =
      std::filesystem::temp_directory_path() / ("fg_tracker_no_assets_" + std::to_string(::getpid()));
  std::filesystem::create_directories(empty_dir);
  try {
    load_object("cube", empty_dir.string());
    FAIL() << "expected a missing-mesh error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing mesh"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_mesh_file((empty_dir / "nothing.obj").string()), std::runtime_error);
  // A file that is not a mesh.
  const std::filesystem::path junk = empty_dir / "junk.obj";
  std::ofstream(junk) << "this is not a mesh\n";
  EXPECT_THROW(load_mesh_file(junk.string()), std::runtime_error);
  // Not a TGA.
  EXPECT_TRUE(read_tga(junk.string()).empty());

  ObjectMesh m = make_lettered_cube(0.05);
  m.triangles[3] = Eigen::Vector3i(0, 1, 99);
  EXPECT_THROW(validate_mesh(m), std::invalid_argument);
  ObjectMesh huge = make_lettered_cube(5.0);  // 5 m: wrong units
  EXPECT_THROW(validate_mesh(huge), std::invalid_argument);
  ObjectMesh nan = make_lettered_cube(0.05);
  nan.vertices[0].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(validate_mesh(nan), std::invalid_argument);
  EXPECT_THROW(SyntheticD415(nan, D415Config{}, Eigen::Isometry3d::Identity(), 1), std::invalid_argument);
  std::filesystem::remove_all(empty_dir);
}

TEST(BadInput, TrackerRejectsWrongFramesAndPoses) {
  const SyntheticD415 cam = make_camera();
  PoseTracker dut(make_lettered_cube(0.05), cam.intrinsics(), cam.T_H_C());
  RgbdFrame frame;
  EXPECT_THROW(dut.update(frame), std::logic_error);  // not initialised
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(dut.initialize(bad), std::invalid_argument);
  dut.initialize(ScriptedMotion(1, 0.043).at(0).object_pose_H);
  frame.colour.create(100, 100);
  frame.depth_mm.create(100, 100);
  EXPECT_THROW(dut.update(frame), std::invalid_argument);
  EXPECT_THROW(camera_pose_in_hand(CameraPlacement{Eigen::Vector3d::Zero(), 0.40, 0.0, 90.0}), std::invalid_argument);
}

TEST(BadInput, AnEmptyFrameDoesNotTrack) {
  // No object in the read-out (all depth missing): the tracker never claims to track.
  SyntheticD415 cam = make_camera();
  PoseTracker dut(make_lettered_cube(0.05), cam.intrinsics(), cam.T_H_C());
  dut.initialize(ScriptedMotion(1, 0.043).at(0).object_pose_H);
  RgbdFrame frame;
  frame.colour = cv::Mat3b::zeros(cam.intrinsics().height, cam.intrinsics().width);
  frame.depth_mm = cv::Mat_<uint16_t>::zeros(cam.intrinsics().height, cam.intrinsics().width);
  frame.roi = cam.intrinsics().full();
  for (int k = 0; k < 10; ++k) {
    const TrackResult r = dut.update(frame);
    EXPECT_NE(r.state, TrackState::kTracking);
    EXPECT_LT(r.quality, 0.1);
  }
}

}  // namespace
}  // namespace fg::tracker_sim
