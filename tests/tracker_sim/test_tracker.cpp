// Tracker behaviour on short scripted sequences: convergence for cube and sphere (and the simulator's assets
// when they are built), the colour term's necessity for a sphere, lost track and re-initialisation.
#include "fg/common/cube_faces.hpp"
#include "fg/tracker_sim/eval_scene.hpp"
#include "fg/tracker_sim/objects.hpp"
#include "fg/tracker_sim/synthetic_camera.hpp"
#include "fg/tracker_sim/tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace fg::tracker_sim {
namespace {

struct RunResult {
  std::vector<double> err_mm;
  std::vector<double> err_deg;
  std::vector<TrackState> states;
  double median_mm() const { return median(err_mm); }
  double median_deg() const { return median(err_deg); }
  static double median(std::vector<double> v) {
    if (v.empty()) return 1e9;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
  int count(TrackState s) const { return static_cast<int>(std::count(states.begin(), states.end(), s)); }
};

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d d = a.transpose() * b;
  return std::acos(std::clamp((d.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

// Runs `frames` frames of the scripted motion; `modify` may change the scene per frame (e.g. hide the object).
template <class Modify>
RunResult run(const ObjectMesh& mesh, int frames, uint64_t seed, TrackerConfig cfg, Modify modify) {
  const Eigen::Isometry3d T_H_C = camera_pose_in_hand(CameraPlacement{});
  SyntheticD415 camera(mesh, D415Config{}, T_H_C, seed);
  PoseTracker dut(mesh, camera.intrinsics(), T_H_C, cfg);
  ScriptedMotion motion(seed, mesh.bounding_radius());
  // Prior 3 mm and 5 deg off the first true pose.
  Eigen::Isometry3d prior = motion.at(0).object_pose_H;
  prior.translation() += Eigen::Vector3d(0.002, -0.002, 0.001);
  prior.linear() = Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() *
                   prior.linear();
  dut.initialize(prior);
  RunResult out;
  RgbdFrame frame;
  for (int k = 0; k < frames; ++k) {
    SceneTruth truth = motion.at(k);
    modify(k, truth, T_H_C);
    camera.capture(truth, dut.requested_roi(), frame);
    const TrackResult r = dut.update(frame);
    out.states.push_back(r.state);
    out.err_mm.push_back(1000.0 * (r.pose_H.translation() - motion.at(k).object_pose_H.translation()).norm());
    out.err_deg.push_back(angle_deg(r.pose_H.linear(), motion.at(k).object_pose_H.linear()));
  }
  return out;
}

// Tracks a still scene for `frames` frames; the last result.
TrackResult track_still(PoseTracker& dut, SyntheticD415& camera, const SceneTruth& truth, int frames) {
  RgbdFrame frame;
  TrackResult r;
  for (int k = 0; k < frames; ++k) {
    camera.capture(truth, dut.requested_roi(), frame);
    r = dut.update(frame);
  }
  return r;
}

RunResult run(const ObjectMesh& mesh, int frames, uint64_t seed, TrackerConfig cfg = {}) {
  return run(mesh, frames, seed, cfg, [](int, SceneTruth&, const Eigen::Isometry3d&) {});
}

TEST(Tracker, CubeConvergesAndFollowsTheMotion) {
  const RunResult r = run(make_lettered_cube(0.05), 240, 3);
  EXPECT_EQ(r.states.back(), TrackState::kTracking);
  EXPECT_EQ(r.count(TrackState::kLost), 0);
  EXPECT_LT(r.median_mm(), 1.0);
  EXPECT_LT(r.median_deg(), 1.0);
  EXPECT_LT(*std::max_element(r.err_mm.begin() + 10, r.err_mm.end()), 3.0);
  EXPECT_LT(*std::max_element(r.err_deg.begin() + 10, r.err_deg.end()), 3.0);
}

TEST(Tracker, SphereNeedsColourToSeeItsSpin) {
  const ObjectMesh sphere = make_patterned_sphere(0.03);
  // Frames 600..749 of seed 5 turn the sphere by about 20 deg (the scripted motion's second segment).
  RunResult colour_errors;
  RunResult depth_errors;
  {
    TrackerConfig depth_only;
    depth_only.use_colour = false;
    const Eigen::Isometry3d T_H_C = camera_pose_in_hand(CameraPlacement{});
    for (int pass = 0; pass < 2; ++pass) {
      TrackerConfig cfg = pass == 0 ? TrackerConfig{} : depth_only;
      SyntheticD415 camera(sphere, D415Config{}, T_H_C, 5);
      PoseTracker dut(sphere, camera.intrinsics(), T_H_C, cfg);
      ScriptedMotion motion(5, 0.03);
      dut.initialize(motion.at(600).object_pose_H);
      RgbdFrame frame;
      RunResult& out = pass == 0 ? colour_errors : depth_errors;
      for (int k = 600; k < 750; ++k) {
        const SceneTruth truth = motion.at(k);
        camera.capture(truth, dut.requested_roi(), frame);
        const TrackResult r = dut.update(frame);
        out.states.push_back(r.state);
        out.err_mm.push_back(1000.0 * (r.pose_H.translation() - truth.object_pose_H.translation()).norm());
        out.err_deg.push_back(angle_deg(r.pose_H.linear(), truth.object_pose_H.linear()));
      }
    }
  }
  EXPECT_EQ(colour_errors.count(TrackState::kLost), 0);
  EXPECT_LT(colour_errors.median_mm(), 1.0);
  EXPECT_LT(colour_errors.median_deg(), 1.0);
  EXPECT_LT(colour_errors.err_deg.back(), 2.0);
  // Depth alone still finds the centre but not the spin: the rotation error grows with the turn.
  EXPECT_LT(depth_errors.median_mm(), 1.5);
  EXPECT_GT(depth_errors.err_deg.back(), 5.0);
}

TEST(Tracker, LosesTrackWhenHiddenAndReinitialises) {
  // Frames 60..89: a large plate between camera and object hides it completely.
  auto hide = [](int k, SceneTruth& t, const Eigen::Isometry3d& T_H_C) {
    if (k < 60 || k >= 90) return;
    Occluder plate;
    plate.type = GeomType::kBox;
    plate.size = Eigen::Vector3d(0.08, 0.08, 0.002);
    plate.pose_H.linear() = T_H_C.linear();
    plate.pose_H.translation() = T_H_C * Eigen::Vector3d(0, 0, 0.31);
    t.occluders.push_back(plate);
  };
  const RunResult r = run(make_lettered_cube(0.05), 200, 4, TrackerConfig{}, hide);
  EXPECT_EQ(r.states[55], TrackState::kTracking);
  // Lost within a few frames of the occlusion, never "tracking" a hidden object for long.
  const auto first_lost = std::find(r.states.begin() + 60, r.states.end(), TrackState::kLost) - r.states.begin();
  EXPECT_LE(first_lost, 66);
  EXPECT_EQ(r.states[80] == TrackState::kReinit || r.states[80] == TrackState::kLost, true);
  // Back to tracking after the plate goes, with small errors.
  const auto back = std::find(r.states.begin() + 90, r.states.end(), TrackState::kTracking) - r.states.begin();
  EXPECT_LT(back, 140);
  EXPECT_EQ(r.states.back(), TrackState::kTracking);
  EXPECT_LT(r.err_mm.back(), 2.0);
  EXPECT_LT(r.err_deg.back(), 2.0);
}

// A stalled machine or camera drops frames: the prediction must carry the last motion over the time that
// actually passed. At 180 deg/s, 6 frames (100 ms) dropped every second; predicting one frame's motion
// instead lost the track at the first drops.
TEST(Tracker, KeepsTheTrackThroughDroppedFrames) {
  const ObjectMesh cube = make_lettered_cube(0.05);
  const Eigen::Isometry3d T_H_C = camera_pose_in_hand(CameraPlacement{});
  for (const uint64_t seed : {1u, 3u}) {
    SyntheticD415 camera(cube, D415Config{}, T_H_C, seed);
    PoseTracker dut(cube, camera.intrinsics(), T_H_C);
    MotionConfig mc;
    mc.segment_s = 2.0;
    ScriptedMotion motion(seed, cube.bounding_radius(), mc);
    dut.initialize(motion.at(0).object_pose_H);
    RgbdFrame frame;
    int lost = 0, drops = 0;
    double worst_after_drop = 0.0;
    for (int k = 0; k < 480; ++k) {
      bool after_drop = false;
      if (k > 0 && k % 60 == 0) {
        k += 6;
        ++drops;
        after_drop = true;
      }
      const SceneTruth truth = motion.at(k);
      const int64_t t = 1000000 + static_cast<int64_t>(std::llround(k * 1e6 / 60.0));
      camera.capture(truth, dut.requested_roi(t), frame);
      frame.capture_utime = t;
      const TrackResult r = dut.update(frame);
      if (k >= 10 && r.state != TrackState::kTracking) ++lost;  // locked on within the first frames
      if (after_drop) worst_after_drop = std::max(worst_after_drop, angle_deg(r.pose_H.linear(), truth.object_pose_H.linear()));
    }
    EXPECT_EQ(drops, 7);
    EXPECT_EQ(lost, 0) << "seed " << seed;
    EXPECT_LT(worst_after_drop, 5.0) << "seed " << seed;
  }
}

// The stack's start: the cube square on each face, a few degrees and millimetres off the prior (tracker_sim
// --start A..F). The first lock must be the prior's turn, not another turn of the cube. (A 180 deg turn was
// once preferred at the start of three of four lockstep stack runs, with the hand and the stand in view;
// this scene without them did not show it: e2e.small_rotation_lockstep checks the tracker's worst error.)
TEST(Tracker, LocksOnTheCubeAsItStartsOnEveryFace) {
  const ObjectMesh cube = make_lettered_cube(0.05);
  const Eigen::Isometry3d T_H_C = camera_pose_in_hand(CameraPlacement{});
  std::string report;
  for (int face = 0; face < 6; ++face) {
    for (const uint64_t seed : {1u, 2u, 3u}) {
      SyntheticD415 camera(cube, D415Config{}, T_H_C, seed);
      PoseTracker dut(cube, camera.intrinsics(), T_H_C);
      SceneTruth truth = ScriptedMotion(seed, cube.bounding_radius()).at(0);
      Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
      prior.translation() = Eigen::Vector3d(0.0, 0.0, -0.13);  // tracker_sim's default position prior
      prior.linear() = cube_face_orientation(face).toRotationMatrix();
      const double yaw = (static_cast<double>(seed) - 2.0) * 2.0 * M_PI / 180.0;
      truth.object_pose_H = prior;
      truth.object_pose_H.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * prior.linear();
      truth.object_pose_H.translation() += Eigen::Vector3d(0.001 * (seed - 2.0), -0.001, -0.005);  // on the stand
      dut.initialize(prior);
      const TrackResult r = track_still(dut, camera, truth, 20);
      const double err = angle_deg(r.pose_H.linear(), truth.object_pose_H.linear());
      if (r.state != TrackState::kTracking || err > 3.0) {
        report += "face " + std::to_string(face) + " seed " + std::to_string(seed) + ": " + std::to_string(err) + " deg\n";
      }
    }
  }
  EXPECT_TRUE(report.empty()) << report;
}

// The open hand and the stand as sim_driver reports them at the start (the first SIM_TRUTH of a cube run):
// MuJoCo geom type, group (0 palm, 1 finger, 2 stand), size, centre and orientation (w x y z) in H.
struct StartGeom {
  int type, group;
  double size[3], pos[3], quat[4];
};
const StartGeom kOpenHandAndStand[] = {
    {5, 0, {0.0600, 0.0080, 0.0}, {0.0, 0.0, 0.008}, {1, 0, 0, 0}},
    {6, 0, {0.0090, 0.0080, 0.0060}, {0.0, 0.040, -0.006}, {1, 0, 0, 0}},
    {6, 0, {0.0090, 0.0080, 0.0060}, {0.0, -0.040, -0.006}, {1, 0, 0, 0}},
    {6, 0, {0.0450, 0.0120, 0.0080}, {0.0, 0.0, -0.008}, {1, 0, 0, 0}},
    {3, 1, {0.0080, 0.0310, 0.0}, {0.04560, 0.0, -0.04713}, {0.98480, 0.0, -0.17366, 0.0}},
    {3, 1, {0.0090, 0.0225, 0.0}, {0.06390, 0.0, -0.09740}, {0.98480, 0.0, -0.17366, 0.0}},
    {2, 1, {0.0100, 0.0, 0.0}, {0.06878, 0.0, -0.11957}, {0.98480, 0.0, -0.17366, 0.0}},
    {3, 1, {0.0080, 0.0310, 0.0}, {-0.04560, 0.0, -0.04713}, {0.0, 0.17366, 0.0, 0.98480}},
    {3, 1, {0.0090, 0.0225, 0.0}, {-0.06390, 0.0, -0.09740}, {0.0, 0.17366, 0.0, 0.98480}},
    {2, 1, {0.0100, 0.0, 0.0}, {-0.06878, 0.0, -0.11957}, {0.0, 0.17366, 0.0, 0.98480}},
    {3, 1, {0.0080, 0.0310, 0.0}, {0.0, 0.05060, -0.04113}, {0.69636, 0.12280, -0.12280, 0.69636}},
    {3, 1, {0.0090, 0.0225, 0.0}, {0.0, 0.06890, -0.09140}, {0.69636, 0.12280, -0.12280, 0.69636}},
    {2, 1, {0.0100, 0.0, 0.0}, {0.0, 0.07378, -0.11357}, {0.69636, 0.12280, -0.12280, 0.69636}},
    {3, 1, {0.0080, 0.0310, 0.0}, {0.0, -0.05060, -0.04113}, {0.69636, -0.12280, -0.12280, -0.69636}},
    {3, 1, {0.0090, 0.0225, 0.0}, {0.0, -0.06890, -0.09140}, {0.69636, -0.12280, -0.12280, -0.69636}},
    {2, 1, {0.0100, 0.0, 0.0}, {0.0, -0.07378, -0.11357}, {0.69636, -0.12280, -0.12280, -0.69636}},
    {6, 2, {0.0360, 0.0280, 0.0150}, {0.0, 0.0, -0.17500}, {1, 0, 0, 0}},  // under the object (x, y added)
};

// The stack's start: the cube on its stand in the open hand, 5 mm below tracker_sim's default position
// prior, within 2 deg and 1 mm of its nominal placement (sim_driver --seed). From the prior the wide fit
// could slide along the faces it sees into a false lock that kept quality 0.5 (a right track scores
// 0.99): in 2 of 60 stack runs starting on face D it did, 12-18 mm off, and the controller stopped. The
// search now also starts from the prior shifted along each hand axis, and refines its runners-up, not
// only its best.
TEST(Tracker, LocksOnTheCubeOnItsStandBelowThePrior) {
  const std::string dir = FG_TRACKER_ASSET_DIR;
  if (!std::filesystem::exists(dir + "/objects.json")) GTEST_SKIP() << "assets not built in " << dir;
  const ObjectMesh cube = load_object("cube", dir);
  const Eigen::Isometry3d T_H_C = camera_pose_in_hand(CameraPlacement{});
  std::string report;
  int cases = 0;
  for (int face = 0; face < 6; ++face) {
    for (uint64_t seed = 101; seed <= 112; ++seed) {
      SyntheticD415 camera(cube, D415Config{}, T_H_C, seed);
      PoseTracker dut(cube, camera.intrinsics(), T_H_C);
      Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
      prior.translation() = Eigen::Vector3d(0.0, 0.0, -0.13);  // tracker_sim's default position prior
      prior.linear() = cube_face_orientation(face).toRotationMatrix();
      std::mt19937_64 rng(seed);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      SceneTruth truth;
      truth.object_pose_H.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180.0 * u(rng), axis).toRotationMatrix() * prior.linear();
      truth.object_pose_H.translation() = Eigen::Vector3d(0.001 * u(rng), 0.001 * u(rng), -0.135);
      for (const StartGeom& g : kOpenHandAndStand) {
        Occluder o;
        o.type = static_cast<GeomType>(g.type);
        o.size = Eigen::Vector3d(g.size[0], g.size[1], g.size[2]);
        o.pose_H.linear() = Eigen::Quaterniond(g.quat[0], g.quat[1], g.quat[2], g.quat[3]).normalized().toRotationMatrix();
        o.pose_H.translation() = Eigen::Vector3d(g.pos[0], g.pos[1], g.pos[2]);
        if (g.group == 2) o.pose_H.translation().head<2>() += truth.object_pose_H.translation().head<2>();
        o.colour = g.group == 0 ? Eigen::Vector3f(0.30F, 0.30F, 0.33F)
                   : g.group == 1 ? Eigen::Vector3f(0.16F, 0.16F, 0.18F)
                                  : Eigen::Vector3f(0.55F, 0.55F, 0.60F);
        truth.occluders.push_back(o);
      }
      dut.initialize(prior);
      const TrackResult r = track_still(dut, camera, truth, 30);
      ++cases;
      const double err_deg = angle_deg(r.pose_H.linear(), truth.object_pose_H.linear());
      const double err_mm = 1000.0 * (r.pose_H.translation() - truth.object_pose_H.translation()).norm();
      if (r.state != TrackState::kTracking || err_deg > 3.0 || err_mm > 2.0) {
        report += "face " + std::to_string(face) + " seed " + std::to_string(seed) + ": " + std::to_string(err_deg) +
                  " deg, " + std::to_string(err_mm) + " mm, quality " + std::to_string(r.quality) + "\n";
      }
    }
  }
  EXPECT_EQ(cases, 72);
  EXPECT_TRUE(report.empty()) << report;
}

// Re-acquiring a cube that turned 37-70 deg about a hand axis while the track was lost (a swing during a
// stall): a box fits the depth equally well in all 24 axis turns, so the search alone locked 90 deg off in
// 9 of these 36 cases; comparing the turns, registered alike, by colour (the anchor's nearest where colour
// ties) leaves none. The modes turn the object about hand axes, so the search tries turns about those
// first: the locks come in half the frames.
TEST(Tracker, ReacquiresACubeInTheRightTurn) {
  const ObjectMesh cube = make_lettered_cube(0.05);
  const Eigen::Isometry3d T_H_C = camera_pose_in_hand(CameraPlacement{});
  int wrong = 0, cases = 0, frames = 0;
  std::string report;
  for (const uint64_t seed : {1u, 2u, 4u}) {
    for (int axis = 0; axis < 3; ++axis) {
      for (const double a : {37.0, 50.0, -40.0, 70.0}) {
        SyntheticD415 camera(cube, D415Config{}, T_H_C, seed);
        PoseTracker dut(cube, camera.intrinsics(), T_H_C);
        const SceneTruth truth = ScriptedMotion(seed, cube.bounding_radius()).at(200 * static_cast<int64_t>(seed));
        Eigen::Isometry3d prior = truth.object_pose_H;
        prior.linear() = Eigen::AngleAxisd(a * M_PI / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix() * prior.linear();
        dut.initialize(prior);
        RgbdFrame frame;
        TrackResult r;
        int k = 0;
        for (; k < 120 && r.state != TrackState::kTracking; ++k) {
          camera.capture(truth, dut.requested_roi(), frame);
          r = dut.update(frame);
        }
        ++cases;
        frames += k;
        const double err = angle_deg(r.pose_H.linear(), truth.object_pose_H.linear());
        if (r.state != TrackState::kTracking || err > 3.0) {
          ++wrong;
          report += "seed " + std::to_string(seed) + " axis " + std::to_string(axis) + " " + std::to_string(a) +
                    " deg: " + std::to_string(err) + " deg off\n";
        }
      }
    }
  }
  EXPECT_EQ(cases, 36);
  EXPECT_EQ(wrong, 0) << report;
  // Frames until the lock, all cases: 119 with the hand-axis turns searched first, 234 without.
  EXPECT_LE(frames, 160);
}

// After a gap the prediction is a guess: a fit must then be as good as a re-acquisition's. A plate hides
// part of a still cube, so its fit lands between the tracking and the re-acquisition quality (0.35, 0.6):
// on the next frame it is kept, after 5 dropped frames it is not (the estimate stays, the track too).
TEST(Tracker, AFitAfterAGapMustBeAsGoodAsAReacquisition) {
  const ObjectMesh cube = make_lettered_cube(0.05);
  const Eigen::Isometry3d T_H_C = camera_pose_in_hand(CameraPlacement{});
  const TrackerConfig cfg;
  for (const int gap : {0, 5}) {
    SyntheticD415 camera(cube, D415Config{}, T_H_C, 3);
    PoseTracker dut(cube, camera.intrinsics(), T_H_C, cfg);
    const SceneTruth still = ScriptedMotion(3, cube.bounding_radius()).at(0);
    dut.initialize(still.object_pose_H);
    RgbdFrame frame;
    TrackResult before;
    int k = 0;
    for (; k < 20; ++k) {
      const int64_t t = 1000000 + k * 16667;
      camera.capture(still, dut.requested_roi(t), frame);
      frame.capture_utime = t;
      before = dut.update(frame);
    }
    ASSERT_EQ(before.state, TrackState::kTracking);
    k += gap;
    SceneTruth hidden = still;
    Occluder plate;
    plate.type = GeomType::kBox;
    plate.size = Eigen::Vector3d(0.04, 0.04, 0.002);
    plate.pose_H.linear() = T_H_C.linear();
    plate.pose_H.translation() = T_H_C * Eigen::Vector3d(-0.028, 0.0, 0.3);
    hidden.occluders.push_back(plate);
    const int64_t t = 1000000 + k * 16667;
    camera.capture(hidden, dut.requested_roi(t), frame);
    frame.capture_utime = t;
    const TrackResult r = dut.update(frame);
    ASSERT_GT(r.quality, cfg.lost_quality) << "the scene no longer lands between the two qualities";
    ASSERT_LT(r.quality, cfg.reinit_quality) << "the scene no longer lands between the two qualities";
    EXPECT_EQ(r.state, TrackState::kTracking);
    EXPECT_EQ(r.accepted, gap == 0) << "gap " << gap;
    if (gap > 0) {
      EXPECT_TRUE(r.pose_H.isApprox(before.pose_H)) << "the estimate moved on a rejected fit";
    }
  }
}

TEST(Tracker, RecoversFromABadPrior) {
  // Start 8 mm and 35 deg off: the re-initialisation search must still lock on the right pose.
  const ObjectMesh cube = make_lettered_cube(0.05);
  const Eigen::Isometry3d T_H_C = camera_pose_in_hand(CameraPlacement{});
  SyntheticD415 camera(cube, D415Config{}, T_H_C, 9);
  PoseTracker dut(cube, camera.intrinsics(), T_H_C);
  ScriptedMotion motion(9, cube.bounding_radius());
  Eigen::Isometry3d prior = motion.at(0).object_pose_H;
  prior.translation() += Eigen::Vector3d(0.006, 0.0, -0.005);
  prior.linear() = Eigen::AngleAxisd(35.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() * prior.linear();
  dut.initialize(prior);
  RgbdFrame frame;
  TrackResult r;
  int k = 0;
  for (; k < 60 && r.state != TrackState::kTracking; ++k) {
    camera.capture(motion.at(k), dut.requested_roi(), frame);
    r = dut.update(frame);
  }
  ASSERT_EQ(r.state, TrackState::kTracking) << "no lock after " << k << " frames";
  for (int j = 0; j < 20; ++j, ++k) {
    camera.capture(motion.at(k), dut.requested_roi(), frame);
    r = dut.update(frame);
  }
  EXPECT_LT(1000.0 * (r.pose_H.translation() - motion.at(k - 1).object_pose_H.translation()).norm(), 1.5);
  EXPECT_LT(angle_deg(r.pose_H.linear(), motion.at(k - 1).object_pose_H.linear()), 1.5);
}

TEST(Tracker, SimulatorAssetsTrack) {
  // The simulator's generated meshes (the single source of geometry) for every object.
  const std::string dir = FG_TRACKER_ASSET_DIR;
  if (!std::filesystem::exists(dir + "/objects.json")) GTEST_SKIP() << "assets not built in " << dir;
  int tested = 0;
  for (const std::string& name : object_names()) {
    // The bunny is optional in the asset build (it comes from an npm package); the others are always made.
    if (name == "bunny" && !std::filesystem::exists(dir + "/bunny_visual.obj")) continue;
    ++tested;
    const ObjectMesh mesh = load_object(name, dir);
    const RunResult r = run(mesh, 120, 11);
    EXPECT_EQ(r.count(TrackState::kLost), 0) << name;
    EXPECT_LT(r.median_mm(), 1.0) << name;
    EXPECT_LT(r.median_deg(), 1.0) << name;
  }
  EXPECT_GE(tested, 4);
}

}  // namespace
}  // namespace fg::tracker_sim

namespace fg::tracker_sim {
namespace {

// Global search in benign conditions (no fingers in view): the orientation from a position prior alone.
// (With fingers occluding it the search does not always lock: the tracker is normally started from the
// known placement, see tracker_sim's --start.)
TEST(Tracker, FindsTheOrientationFromAPositionPriorAlone) {
  for (const ObjectMesh& mesh : {make_lettered_cube(0.05), make_patterned_sphere(0.03)}) {
    const Eigen::Isometry3d T_H_C = camera_pose_in_hand(CameraPlacement{});
    SyntheticD415 camera(mesh, D415Config{}, T_H_C, 21);
    PoseTracker dut(mesh, camera.intrinsics(), T_H_C);
    ScriptedMotion motion(21, mesh.bounding_radius());
    dut.initialize_search(motion.at(0).object_pose_H.translation() + Eigen::Vector3d(0.004, -0.003, 0.0));
    RgbdFrame frame;
    TrackResult r;
    int k = 0;
    auto unoccluded = [&](int i) {
      SceneTruth t = motion.at(i);
      t.occluders.clear();
      return t;
    };
    for (; k < 130 && r.state != TrackState::kTracking; ++k) {
      camera.capture(unoccluded(k), dut.requested_roi(), frame);
      r = dut.update(frame);
    }
    ASSERT_EQ(r.state, TrackState::kTracking) << mesh.name << ": no lock after " << k << " frames";
    for (int j = 0; j < 20; ++j, ++k) {
      camera.capture(unoccluded(k), dut.requested_roi(), frame);
      r = dut.update(frame);
    }
    const Eigen::Isometry3d gt = motion.at(k - 1).object_pose_H;
    EXPECT_LT(1000.0 * (r.pose_H.translation() - gt.translation()).norm(), 1.5) << mesh.name;
    EXPECT_LT(angle_deg(r.pose_H.linear(), gt.linear()), 2.0) << mesh.name;
  }
}

}  // namespace
}  // namespace fg::tracker_sim
