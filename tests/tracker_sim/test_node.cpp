// The process logic without transport: truth messages in, valid object_pose_t out with capture time, latency
// and state; bad truth (wrong object, NaN, off camera, stale) rejected and counted.
#include "fg/common/cube_faces.hpp"
#include "fg/common/validate.hpp"
#include "fg/tracker_sim/eval_scene.hpp"
#include "fg/tracker_sim/objects.hpp"
#include "fg/tracker_sim/tracker_node.hpp"
#include "truth_message.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

namespace fg::tracker_sim {
namespace {

using testing::truth_message;

NodeConfig config_for(const ScriptedMotion& motion) {
  NodeConfig cfg;
  cfg.object = "cube";
  cfg.latency_ms = 35.0;
  Eigen::Isometry3d prior = motion.at(0).object_pose_H;
  prior.translation() += Eigen::Vector3d(0.002, 0.001, -0.002);
  cfg.prior_pose_H = prior;
  return cfg;
}

// A frame whose registration is rejected (here the object jumps 20 mm, past the step limit, for two frames)
// repeats the last estimate with the capture time of the image it came from: a consumer must not take a
// frozen estimate for a new measurement. Back in place, estimates are fresh again.
TEST(TrackerNode, ARejectedFrameRepeatsTheEstimateWithItsOwnCaptureTime) {
  const ObjectMesh cube = make_lettered_cube(0.05);
  const ScriptedMotion motion(2, cube.bounding_radius());
  TrackerNode dut(cube, config_for(motion));
  int64_t last_fresh = 0;
  int coasted = 0;
  for (int k = 0; k < 60; ++k) {
    const int64_t t = k * 1000000 / 60;
    SceneTruth scene = motion.at(k);
    const bool jumped = k == 40 || k == 41;
    if (jumped) scene.object_pose_H.translation().z() -= 0.020;
    const fglcm::sim_truth_t truth = truth_message(scene, "cube", t, k);
    const auto pose = dut.on_frame(t, &truth, 0.0, /*lockstep=*/true);
    ASSERT_TRUE(pose.has_value()) << dut.last_error();
    EXPECT_EQ(pose->utime, t + 35000);
    if (k < 30) continue;
    ASSERT_EQ(pose->tracking_state, fglcm::object_pose_t::STATE_TRACKING) << "frame " << k;
    if (jumped) {
      EXPECT_EQ(pose->capture_utime, last_fresh) << "frame " << k;
      EXPECT_LT(pose->quality, 0.35);
      ++coasted;
    } else {
      EXPECT_EQ(pose->capture_utime, t) << "frame " << k;
      last_fresh = t;
    }
  }
  EXPECT_EQ(coasted, 2);
  EXPECT_EQ(dut.counts().coasted_frames, 2);
  // The repeated estimates are not scored against the jumped truth (20 mm away).
  EXPECT_LT(dut.counts().max_err_mm, 5.0);
}

TEST(TrackerNode, PublishesValidPosesWithLatency) {
  const ObjectMesh cube = make_lettered_cube(0.05);
  const ScriptedMotion motion(2, cube.bounding_radius());
  TrackerNode dut(cube, config_for(motion));
  int tracked = 0;
  for (int k = 0; k < 90; ++k) {
    const int64_t t = k * 1000000 / 60;
    const fglcm::sim_truth_t truth = truth_message(motion.at(k), "cube", t - 2000, k);
    const auto pose = dut.on_frame(t, &truth, 0.0, /*lockstep=*/true);
    ASSERT_TRUE(pose.has_value()) << dut.last_error();
    std::string why;
    ASSERT_TRUE(fg::validate(*pose, &why)) << why;
    EXPECT_EQ(pose->capture_utime, t - 2000);
    EXPECT_EQ(pose->utime - pose->capture_utime, 35000);
    EXPECT_EQ(pose->frame_seq, k);
    if (pose->tracking_state == fglcm::object_pose_t::STATE_TRACKING) {
      ++tracked;
      const Eigen::Vector3d p(pose->position[0], pose->position[1], pose->position[2]);
      EXPECT_LT((p - motion.at(k).object_pose_H.translation()).norm(), 0.002);
      EXPECT_GT(pose->quality, 0.5);
      EXPECT_GT(pose->n_inliers, 100);
    }
  }
  EXPECT_GT(tracked, 80);
  const auto preview = dut.make_preview();
  ASSERT_TRUE(preview.has_value());
  std::string why;
  EXPECT_TRUE(fg::validate(*preview, &why)) << why;
  int object_depth = 0;
  for (int y = 0; y < fglcm::camera_preview_t::HEIGHT; ++y)
    for (int x = 0; x < fglcm::camera_preview_t::WIDTH; ++x)
      object_depth += (preview->depth_mm[y][x] > 300 && preview->depth_mm[y][x] < 500) ? 1 : 0;
  EXPECT_GT(object_depth, 100);  // the hand and the object appear in the preview's depth
}

TEST(TrackerNode, RejectsAndCountsBadTruth) {
  const ObjectMesh cube = make_lettered_cube(0.05);
  const ScriptedMotion motion(2, cube.bounding_radius());
  TrackerNode dut(cube, config_for(motion));
  const int64_t t = 1000000;
  EXPECT_FALSE(dut.on_frame(t, nullptr, 0.0, true).has_value());
  EXPECT_EQ(dut.counts().truth_stale, 1);

  fglcm::sim_truth_t wrong = truth_message(motion.at(0), "duck", t, 0);
  EXPECT_FALSE(dut.on_frame(t, &wrong, 0.0, true).has_value());
  EXPECT_NE(dut.last_error().find("object 'duck'"), std::string::npos) << dut.last_error();

  fglcm::sim_truth_t nan = truth_message(motion.at(0), "cube", t, 0);
  nan.object_position[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(dut.on_frame(t, &nan, 0.0, true).has_value());
  EXPECT_NE(dut.last_error().find("non-finite"), std::string::npos) << dut.last_error();

  SceneTruth away = motion.at(0);
  away.object_pose_H.translation() = Eigen::Vector3d(0.0, 0.0, 1.5);
  fglcm::sim_truth_t off = truth_message(away, "cube", t, 0);
  EXPECT_FALSE(dut.on_frame(t, &off, 0.0, true).has_value());
  EXPECT_NE(dut.last_error().find("off camera"), std::string::npos) << dut.last_error();

  fglcm::sim_truth_t big = truth_message(motion.at(0), "cube", t, 0);
  big.geom_size[1][0] = 5.0;
  EXPECT_FALSE(dut.on_frame(t, &big, 0.0, true).has_value());
  EXPECT_EQ(dut.counts().truth_rejected, 4);

  fglcm::sim_truth_t old = truth_message(motion.at(0), "cube", t - 200000, 0);
  EXPECT_FALSE(dut.on_frame(t, &old, 0.0, true).has_value());
  EXPECT_EQ(dut.counts().truth_stale, 2);
  EXPECT_NE(dut.last_error().find("old"), std::string::npos);

  // Unsupported geom types (a mesh geom) are left out and counted, the frame still taken.
  fglcm::sim_truth_t mesh_geom = truth_message(motion.at(0), "cube", t, 0);
  mesh_geom.geom_type[2] = 7;
  EXPECT_TRUE(dut.on_frame(t, &mesh_geom, 0.0, true).has_value());
  EXPECT_EQ(dut.counts().skipped_geoms, 1);
  EXPECT_EQ(dut.counts().frames, 1);

  // Real time: the truth's simulated time is not stack time; age comes from its receive time and the
  // capture time is now.
  const fglcm::sim_truth_t sim_time_truth = truth_message(motion.at(1), "cube", 16667, 1);
  const auto real = dut.on_frame(1700000000000000, &sim_time_truth, 3.0, /*lockstep=*/false);
  ASSERT_TRUE(real.has_value()) << dut.last_error();
  EXPECT_EQ(real->capture_utime, 1700000000000000);
  EXPECT_EQ(real->utime, 1700000000000000 + 35000);
  EXPECT_FALSE(dut.on_frame(1700000000016667, &sim_time_truth, 80.0, false).has_value());  // received 80 ms ago
  EXPECT_EQ(dut.counts().truth_stale, 3);
}

// Sample PNG frames are rendered and written on the writer's own thread: on_frame only hands the scene
// over. Every offered sample that is not skipped (one still being written) ends up as a file, also the
// last one, once flushed; a sample that cannot be written is counted with its reason.
TEST(TrackerNode, SampleFramesAreWrittenOffTheFramePath) {
  const ObjectMesh cube = make_lettered_cube(0.05);
  const ScriptedMotion motion(2, cube.bounding_radius());
  NodeConfig cfg = config_for(motion);
  cfg.frames_dir = ::testing::TempDir() + "fg_samples_" + std::to_string(::getpid());
  cfg.frame_every = 10;
  std::filesystem::remove_all(cfg.frames_dir);
  {
    TrackerNode dut(cube, cfg);
    for (int k = 0; k < 60; ++k) {
      const int64_t t = k * 1000000 / 60;
      const fglcm::sim_truth_t truth = truth_message(motion.at(k), "cube", t, k);
      ASSERT_TRUE(dut.on_frame(t, &truth, 0.0, /*lockstep=*/true).has_value()) << dut.last_error();
    }
    dut.flush_samples();
    const NodeCounts& c = dut.counts();
    EXPECT_EQ(c.frames_written + c.samples_skipped, 6);  // frames 0, 10, ..., 50
    EXPECT_GE(c.frames_written, 1);
    EXPECT_EQ(c.samples_failed, 0);
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(cfg.frames_dir)) {
      EXPECT_GT(std::filesystem::file_size(e.path()), 1000u) << e.path();
      ++files;
    }
    EXPECT_EQ(files, c.frames_written);
    EXPECT_TRUE(std::filesystem::exists(cfg.frames_dir + "/frame_000000.png"));
    // The folder goes away under the writer: the next sample fails, is counted and says why.
    std::filesystem::remove_all(cfg.frames_dir);
    const fglcm::sim_truth_t truth = truth_message(motion.at(60), "cube", 1000000, 60);
    ASSERT_TRUE(dut.on_frame(1000000, &truth, 0.0, true).has_value());
    dut.flush_samples();
    EXPECT_EQ(dut.counts().samples_failed, 1);
    EXPECT_NE(dut.sample_error().find("frame_000060.png"), std::string::npos) << dut.sample_error();
  }
  std::filesystem::remove_all(cfg.frames_dir);
}

// The tools' --start and --prior-position: a face letter, a quaternion or "search"; bad text is refused by
// name rather than read as something else.
TEST(StartPrior, FacesQuaternionsAndSearch) {
  Eigen::Vector3d pos;
  const auto a = parse_start_prior("A", "0,0,-0.13", &pos);
  ASSERT_TRUE(a.has_value());
  EXPECT_TRUE(pos.isApprox(Eigen::Vector3d(0, 0, -0.13)));
  EXPECT_TRUE(a->translation().isApprox(pos));
  EXPECT_TRUE(a->linear().isApprox(cube_face_orientation(0).toRotationMatrix()));
  const auto q = parse_start_prior("0,0,0,1", "0.01,0,-0.1", &pos);  // 180 deg about z
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->linear()(0, 0), -1.0, 1e-12);
  EXPECT_FALSE(parse_start_prior("search", "0,0,-0.13", &pos).has_value());
  EXPECT_TRUE(pos.isApprox(Eigen::Vector3d(0, 0, -0.13)));
  // Not a unit quaternion: refused, as the controller refuses it for its --start (both get launch.sh's).
  for (const char* bad : {"Q", "1,0,0", "0,0,0,0", "0,0,0,2", "1,x,0,0", "1,0,0,nan", ""}) {
    EXPECT_THROW(parse_start_prior(bad, "0,0,-0.13", &pos), std::invalid_argument) << bad;
  }
  for (const char* bad : {"0,0", "0,0,-0.13,1", "0,0,inf", "0;0;0"}) {
    EXPECT_THROW(parse_start_prior("A", bad, &pos), std::invalid_argument) << bad;
  }
}

// The photometric term by default only for the objects whose shape alone leaves the pose ambiguous.
TEST(ColourFlag, AutoIsOnOnlyForTheSymmetricShapes) {
  EXPECT_TRUE(resolve_colour_flag("auto", "cube"));
  EXPECT_TRUE(resolve_colour_flag("auto", "sphere"));
  for (const char* o : {"truck", "duck", "bunny"}) {
    EXPECT_FALSE(resolve_colour_flag("auto", o)) << o;
    EXPECT_TRUE(resolve_colour_flag("on", o)) << o;
  }
  EXPECT_FALSE(resolve_colour_flag("off", "cube"));
  EXPECT_THROW(resolve_colour_flag("yes", "cube"), std::invalid_argument);
}

}  // namespace
}  // namespace fg::tracker_sim
