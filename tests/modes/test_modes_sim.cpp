// Short lockstep runs of the Model Q mode executor on the simulated hand (1 kHz physics, 200 Hz servo
// status, 60 Hz control, pose estimates with tracker-like noise and latency): the canonical grasp, yaw
// steps with and without a regrasp, roll steps, y and z translation, and bad inputs mid-run. Every check
// is on simulator truth.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fg/modes/characterize.hpp"
#include "fg/modes/model_q_modes.hpp"
#include "fg/modes/sim_rig.hpp"

namespace fg::modes {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Trial {
  explicit Trial(uint64_t seed = 3, const std::string& object = "cube") {
    RigConfig rc;
    rc.object = object;
    rc.seed = seed;
    rig = std::make_unique<SimRig>(rc);
    ex = std::make_unique<ModelQExecutor>(rig->object_model(), object == "cube" ? GaitConfig{} : gait_for(object));
  }
  Eigen::Quaterniond q() const { return to_eigen(rig->sim().object_state().pose.orientation); }
  Eigen::Vector3d p() const {
    const auto s = rig->sim().object_state();
    return {s.pose.position[0], s.pose.position[1], s.pose.position[2]};
  }
  std::unique_ptr<SimRig> rig;
  std::unique_ptr<ModelQExecutor> ex;
};

void grasp(Trial& r) {
  const StepResult g = r.rig->grasp(*r.ex);
  ASSERT_EQ(g.status, Status::kDone) << g.failure;
  ASSERT_FALSE(r.rig->sim().dropped());
}

// A rig at the stack's pose latency (the tracker publishes 35 ms after capture: 3 frames), as
// mode_characterize measures.
RigConfig at_stack_latency(uint64_t seed, const std::string& object = "cube") {
  RigConfig rc;
  rc.object = object;
  rc.seed = seed;
  rc.noise.min_latency_frames = rc.noise.max_latency_frames = 3;
  return rc;
}

// An observer that pushes the object once, the first time the executor is in `phase`: a torque about
// hand x (N m) for 0.3 s, as scripts/fig9b.sh pushes in roll.
std::function<void(const TickInfo&)> roll_push_in(SimRig& rig, const std::string& phase, double torque, bool* pushed) {
  *pushed = false;
  return [&rig, phase, torque, pushed](const TickInfo& t) {
    if (*pushed || t.result.phase != phase) return;
    *pushed = true;
    fg::sim::Perturbation p;
    p.torque = {torque, 0.0, 0.0};
    p.duration = 0.3;
    EXPECT_TRUE(rig.sim().perturb(p));
  };
}

// A sequence of steps from the canonical grasp at the stack's pose latency, as mode_characterize
// --sequence runs it (the same seed gives the same run).
CharacterizeResult run_sequence(const std::string& object, uint64_t seed, const GaitConfig& gait,
                                const std::vector<std::pair<Mode, double>>& seq) {
  CharacterizeOptions o;
  o.object = object;
  o.seed = seed;
  o.min_latency_frames = o.max_latency_frames = 3;
  o.gait = gait;
  o.sequence = seq;
  CharacterizeResult r;
  run_sequence_suite(o, &r);
  return r;
}

TEST(Characterize, ParsesASequenceAndNamesABadItem) {
  std::vector<std::pair<Mode, double>> seq;
  std::string why;
  ASSERT_TRUE(parse_sequence("yaw:+90x3,roll:-15,y:5,z:-2.5", &seq, &why)) << why;
  ASSERT_EQ(seq.size(), 6u);
  EXPECT_EQ(seq[0].first, Mode::kRotZ);
  EXPECT_NEAR(seq[2].second, 90 * kDeg, 1e-12);
  EXPECT_EQ(seq[3].first, Mode::kRotX);
  EXPECT_NEAR(seq[3].second, -15 * kDeg, 1e-12);
  EXPECT_EQ(seq[4].first, Mode::kTransY);
  EXPECT_NEAR(seq[4].second, 0.005, 1e-12);
  EXPECT_NEAR(seq[5].second, -0.0025, 1e-12);
  for (const char* bad : {"", "yaw", "pitch:10", "yaw:abc", "yaw:10q", "yaw:0", "yaw:400", "z:25", "yaw:10x0",
                          "yaw:10x101", "yaw:10x", "roll:nan", "yaw:90,,roll:90", "yaw:90x100,yaw:90x100,yaw:90x100,"
                          "yaw:90x100,yaw:90x100,yaw:90x1"}) {
    EXPECT_FALSE(parse_sequence(bad, &seq, &why)) << bad;
    EXPECT_TRUE(seq.empty()) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
  EXPECT_FALSE(parse_sequence("yaw:90,pitch:5", &seq, &why));
  EXPECT_NE(why.find("'pitch:5'"), std::string::npos) << why;
}


// A synthetic acceptance result that meets every criterion, then each criterion broken on its own.
TEST(Characterize, JudgesEachAcceptanceCriterionOnItsOwn) {
  auto step = [](const std::string& suite, Mode m, double asked, double got, int64_t regrasps = 0) {
    StepRecord s;
    s.suite = suite;
    s.mode = m;
    s.requested = asked;
    s.achieved = got;
    s.ok = true;
    s.regrasps = regrasps;
    return s;
  };
  CharacterizeResult good;
  good.yaw_pos = good.yaw_neg = good.roll_pos = good.roll_neg = 400 * kDeg;
  good.y_pos = good.y_neg = good.z_pos = good.z_neg = 0.006;
  good.mixed_final_error = 2 * kDeg;
  good.yaw_s_per_90 = 4.6;
  good.roll_s_per_90 = 5.5;
  good.randomised_runs = 20;
  good.rho_est = 0.16;
  // Fig. 7: a yaw hand-over series of the paper's shape (small errors kept, large ones turned toward
  // square), and roll and pitch kept through the transfer (as the paper's hand; ours squares them).
  auto fig7 = [](char axis, const std::string& method, double p, double after) {
    Fig7Record f;
    f.axis = axis;
    f.method = method;
    f.perturbation = p;
    f.success = true;
    const int k = axis == 'x' ? 0 : axis == 'y' ? 1 : 2;
    f.before[k] = p;
    f.after[k] = after;
    return f;
  };
  for (const double p : {-0.5, -0.4, -0.1, 0.1, 0.4, 0.5}) {
    good.fig7.push_back(fig7('z', "palm", p, std::abs(p) < 0.2 ? 0.95 * p : std::copysign(0.12, p)));
  }
  for (const char axis : {'x', 'y'}) {
    for (const double p : {-0.2, 0.2}) good.fig7.push_back(fig7(axis, "stand", p, 0.9 * p));
  }
  for (int i = 0; i < 5; ++i) good.steps.push_back(step("steps", Mode::kRotZ, 90 * kDeg, 90 * kDeg, 1));
  good.steps.push_back(step("steps", Mode::kRotZ, 5 * kDeg, 6 * kDeg));
  good.steps.push_back(step("randomised", Mode::kRotX, 15 * kDeg, 10 * kDeg));
  good.steps.push_back(step("randomised", Mode::kRotX, -15 * kDeg, -12 * kDeg));
  good.steps.push_back(step("steps", Mode::kRotX, 15 * kDeg, 14 * kDeg));

  auto lines = judge_acceptance(good);
  ASSERT_EQ(lines.size(), 11u);
  for (const auto& a : lines) EXPECT_TRUE(a.met) << a.criterion << ": " << a.figure;
  EXPECT_FALSE(lines[9].of_issue);  // the chained rolls and the kept roll and pitch: ours, beside the issue's nine
  EXPECT_FALSE(lines[10].of_issue);
  EXPECT_NE(lines[4].figure.find("mean |error| 4.00 deg over 2"), std::string::npos) << lines[4].figure;

  auto broken = [&](int index, const std::function<void(CharacterizeResult&)>& change) {
    CharacterizeResult r = good;
    change(r);
    const auto l = judge_acceptance(r);
    for (std::size_t i = 0; i < l.size(); ++i) {
      EXPECT_EQ(l[i].met, static_cast<int>(i) != index) << "breaking " << index << ", line " << i << ": " << l[i].criterion;
    }
  };
  broken(0, [](CharacterizeResult& r) { r.yaw_neg = 359 * kDeg; });
  broken(0, [](CharacterizeResult& r) { for (auto& s : r.steps) s.regrasps = 0; });
  broken(0, [](CharacterizeResult& r) { r.steps[0].dropped = true; });
  broken(1, [](CharacterizeResult& r) { r.roll_pos = 300 * kDeg; });
  broken(2, [](CharacterizeResult& r) { r.mixed_final_error = 6 * kDeg; });
  broken(2, [](CharacterizeResult& r) { r.mixed_final_error = -1.0; });  // not completed
  broken(3, [](CharacterizeResult& r) { r.steps[5].achieved = 8 * kDeg; });
  broken(4, [](CharacterizeResult& r) { r.steps[6].achieved = 1 * kDeg; });
  broken(4, [](CharacterizeResult& r) { r.steps[6].ok = r.steps[7].ok = false; });  // no step completed
  broken(5, [](CharacterizeResult& r) { r.roll_s_per_90 = 6.1; });
  broken(6, [](CharacterizeResult& r) { r.z_neg = 0.004; });
  broken(7, [](CharacterizeResult& r) { r.randomised_drops = 1; });
  broken(8, [](CharacterizeResult& r) { r.rho_est = 0.0; });
  broken(8, [](CharacterizeResult& r) {  // large yaw errors kept: not the paper's shape
    for (auto& f : r.fig7) {
      if (f.method == "palm") f.after = f.before;
    }
  });
  broken(8, [](CharacterizeResult& r) {  // small ones squared
    for (auto& f : r.fig7) {
      if (f.method == "palm" && std::abs(f.perturbation) < 0.2) f.after.z() = 0.0;
    }
  });
  broken(9, [](CharacterizeResult& r) { r.steps[8].achieved = 30 * kDeg; });
  broken(10, [](CharacterizeResult& r) {  // roll and pitch squared, as 3-4's pads do
    for (auto& f : r.fig7) {
      if (f.method == "stand") f.after.setZero();
    }
  });
}
TEST(FrameRecorder, RefusesBadOptions) {
  FrameOptions o;
  o.dir = "";
  EXPECT_THROW(FrameRecorder{o}, std::invalid_argument);
  o.dir = "frames";
  o.every_s = 0.0;
  EXPECT_THROW(FrameRecorder{o}, std::invalid_argument);
  o.every_s = 0.5;
  o.max_frames = 0;
  EXPECT_THROW(FrameRecorder{o}, std::invalid_argument);
}

TEST(FrameRecorder, AFolderItCannotMakeStopsItAndSaysWhy) {
  // Under a regular file no folder can be made (not even by root): no frame, the reason kept, no sheet.
  Trial r;
  FrameOptions o;
  o.dir = std::string(__FILE__) + "/frames";
  FrameRecorder rec(o);
  rec.maybe_capture(r.rig->sim(), "start");
  EXPECT_EQ(rec.written(), 0);
  EXPECT_NE(rec.error().find("cannot make the folder"), std::string::npos) << rec.error();
  std::string why;
  EXPECT_FALSE(rec.write_sheet(&why));
  EXPECT_EQ(why, rec.error());
}

TEST(ModesSim, CanonicalGraspSettlesUnderTheAxle) {
  Trial r;
  grasp(r);
  EXPECT_EQ(r.ex->grasp_state(), GraspState::kPair);
  EXPECT_TRUE(r.ex->settled());
  // Centre of mass centred and a few mm below the pinch axle, orientation barely changed.
  EXPECT_NEAR(r.p().y(), 0.0, 0.003);
  EXPECT_LT(r.p().z(), r.ex->axle_z());
  EXPECT_GT(r.p().z(), r.ex->axle_z() - 0.010);
  EXPECT_LT(r.q().angularDistance(Eigen::Quaterniond::Identity()), 5 * kDeg);
  r.rig->idle(*r.ex, 2.0);
  EXPECT_FALSE(r.rig->sim().dropped());
  EXPECT_GT(r.rig->sim().object_hand_contacts(), 0);
}

// The settle turns the palm to the cube's yaw residual before 1-2 pinch: the pinch is square to the
// faces (the palm's angle matches the cube's yaw modulo 90 deg), so a yaw stroke takes the cube to the
// full palm limit past its square.
TEST(ModesSim, TheSettlePinchesSquareToTheFaces) {
  for (double start_yaw : {6.0, -6.0}) {
    Trial r;
    // Placed yawed off square: 3-4's take keeps a yaw error this small (Fig. 7's rho is about 10 deg).
    fg::sim::Pose start = r.rig->canonical_start();
    const Eigen::Quaterniond q0(start.orientation[0], start.orientation[1], start.orientation[2], start.orientation[3]);
    const Eigen::Quaterniond q1 = Eigen::Quaterniond(Eigen::AngleAxisd(start_yaw * kDeg, Eigen::Vector3d::UnitZ())) * q0;
    start.orientation = {q1.w(), q1.x(), q1.y(), q1.z()};
    r.rig->reset(start);
    grasp(r);
    const Eigen::Matrix3d R = r.q().toRotationMatrix();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const double residual = yaw - (M_PI / 2) * std::round(yaw / (M_PI / 2));
    EXPECT_GT(std::abs(residual), 2 * kDeg) << "start yaw " << start_yaw;
    EXPECT_NEAR(r.rig->status().position[3], residual, 1.5 * kDeg) << "start yaw " << start_yaw;
  }
}

// Right after a roll the cube hangs in 1-2's pinch: a yaw whose slip to square at the palm limit is
// clear of 45 deg starts from there, without a settle first (3.5-4 s saved), within the 6 s budget.
// One of the two directions always qualifies (the cube's yaw residual is against at most one).
TEST(ModesSim, YawRightAfterARollSkipsTheSettleWhenItCan) {
  int skipped = 0;
  for (double sign : {1.0, -1.0}) {
    Trial r(4);
    std::vector<std::string> trace;
    r.ex->set_trace([&trace](const std::string& t) { trace.push_back(t); });
    grasp(r);
    ASSERT_EQ(r.rig->act(*r.ex, {Mode::kRotX, 90 * kDeg}).status, Status::kDone);
    ASSERT_FALSE(r.rig->sim().dropped());
    trace.clear();
    const Eigen::Quaterniond q0 = r.q();
    const double t0 = r.rig->sim().time();
    const StepResult s = r.rig->act(*r.ex, {Mode::kRotZ, sign * 90 * kDeg});
    ASSERT_EQ(s.status, Status::kDone) << s.failure;
    EXPECT_FALSE(r.rig->sim().dropped());
    EXPECT_NEAR(relative_twists(r.q(), q0).z(), sign * 90 * kDeg, 10 * kDeg);
    bool no_settle = false, settled = false;
    for (const std::string& t : trace) {
      if (t.find("yaw from the hang") != std::string::npos && t.find("no settle") != std::string::npos) no_settle = true;
      if (t.find("end settled") != std::string::npos) settled = true;
    }
    EXPECT_NE(no_settle, settled) << "sign " << sign;
    if (no_settle) {
      ++skipped;
      EXPECT_LE(r.rig->sim().time() - t0, 6.0) << "sign " << sign;
    }
  }
  EXPECT_GE(skipped, 1);
}

// A hang deeper than yaw_hang_depth below the settled height (here from a 9 mm swing radius) settles
// first: from there 3-4's take at the palm limit was too low and dropped the cube in 7 of 8 sequences.
TEST(ModesSim, YawAfterADeepHangSettlesFirst) {
  RigConfig rc;
  rc.seed = 4;
  SimRig rig(rc);
  GaitConfig gc;
  gc.swing_radius = 0.009;
  ModelQExecutor ex(rig.object_model(), gc);
  std::vector<std::string> trace;
  ex.set_trace([&trace](const std::string& t) { trace.push_back(t); });
  ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
  ASSERT_EQ(rig.act(ex, {Mode::kRotX, 90 * kDeg}).status, Status::kDone);
  trace.clear();
  const StepResult s = rig.act(ex, {Mode::kRotZ, 90 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_FALSE(rig.sim().dropped());
  bool settle_first = false;
  for (const std::string& t : trace) {
    if (t.find("yaw from the hang") != std::string::npos && t.find("settle first") != std::string::npos) settle_first = true;
  }
  EXPECT_TRUE(settle_first);
}

TEST(ModesSim, SmallYawStepIsThePalmStroke) {
  Trial r;
  grasp(r);
  const Eigen::Quaterniond q0 = r.q();
  const StepResult s = r.rig->act(*r.ex, {Mode::kRotZ, 5 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  const Eigen::Vector3d tw = relative_twists(r.q(), q0);
  EXPECT_NEAR(tw.z(), 5 * kDeg, 2.5 * kDeg);
  EXPECT_LT(std::hypot(tw.x(), tw.y()), 2 * kDeg);
  EXPECT_EQ(r.ex->regrasps(), 0);
}

TEST(ModesSim, YawNinetyRegraspsBetweenThePairs) {
  for (double sign : {1.0, -1.0}) {
    Trial r(5);
    grasp(r);
    const Eigen::Quaterniond q0 = r.q();
    const double t0 = r.rig->sim().time();
    const StepResult s = r.rig->act(*r.ex, {Mode::kRotZ, sign * 90 * kDeg});
    ASSERT_EQ(s.status, Status::kDone) << s.failure;
    EXPECT_FALSE(r.rig->sim().dropped());
    EXPECT_EQ(r.ex->regrasps(), 1);
    EXPECT_NEAR(relative_twists(r.q(), q0).z(), sign * 90 * kDeg, 10 * kDeg);
    EXPECT_LE(r.rig->sim().time() - t0, 6.0);
  }
}

TEST(ModesSim, RollNinetyBySwingAndSmallRoll) {
  Trial r(7);
  grasp(r);
  Eigen::Quaterniond q0 = r.q();
  StepResult s = r.rig->act(*r.ex, {Mode::kRotX, 90 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_FALSE(r.rig->sim().dropped());
  EXPECT_EQ(r.ex->swings(), 1);
  Eigen::Vector3d tw = relative_twists(r.q(), q0);
  EXPECT_NEAR(tw.x(), 90 * kDeg, 20 * kDeg);
  EXPECT_LT(std::hypot(tw.y(), tw.z()), 5 * kDeg);
  // A 15 deg roll from the canonical grasp.
  Trial r2(8);
  grasp(r2);
  q0 = r2.q();
  s = r2.rig->act(*r2.ex, {Mode::kRotX, -15 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_NEAR(relative_twists(r2.q(), q0).x(), -15 * kDeg, 7.5 * kDeg);
  EXPECT_FALSE(r2.rig->sim().dropped());
}

// A tilt 3-4 cannot square before 1-2 let go (forced here: a tolerance below the estimate's noise and no
// difference to square with) ends the action with both pairs holding, unless the action may retreat
// once: 3-4 let go, 1-2 keep the cube as before the take, and the job plans on from there. Either way
// the cube stays in the hand.
TEST(ModesSim, ATiltThreeFourCannotSquareIsLeftToOneTwo) {
  for (const int retreats : {0, 1}) {
    Trial r(5);
    GaitConfig g;
    g.square_tol = 0.001;
    g.square_accept = 0.001;
    g.square_max_difference = 0.0;
    g.square_retreats = retreats;
    r.ex = std::make_unique<ModelQExecutor>(r.rig->object_model(), g);
    grasp(r);
    const StepResult s = r.rig->act(*r.ex, {Mode::kRotX, 90 * kDeg});
    EXPECT_FALSE(r.rig->sim().dropped()) << "retreats " << retreats;
    EXPECT_GT(r.rig->sim().object_hand_contacts(), 0) << "retreats " << retreats;
    if (retreats == 0) {
      EXPECT_EQ(s.status, Status::kFailed);
      EXPECT_NE(s.failure.find("could not square"), std::string::npos) << s.failure;
    } else {
      EXPECT_EQ(s.status, Status::kDone) << s.failure;
      // Held by 1-2 alone afterwards: a yaw stroke turns it with the palm.
      const Eigen::Quaterniond q0 = r.q();
      const StepResult y = r.rig->act(*r.ex, {Mode::kRotZ, 10 * kDeg});
      EXPECT_EQ(y.status, Status::kDone) << y.failure;
      EXPECT_NEAR(relative_twists(r.q(), q0).z(), 10 * kDeg, 3 * kDeg);
      EXPECT_FALSE(r.rig->sim().dropped());
    }
  }
}

// A roll right after a yaw that left the palm far from zero: the cube is square to 1-2 and 40 deg off
// square to 3-4, which squeezed it out of the hand when they took it so (the stack's random goals, yaw
// 38-55 deg then a roll). The palm turns back first with 1-2 pinching; the roll then lands, about hand x,
// with the yaw undone (palm_back_before_take). With the turn back disabled the same roll drops the cube.
TEST(ModesSim, ARollWithThePalmFarFromZeroTurnsItBackWithOneTwoFirst) {
  // At the stack's pose latency (3 frames), like the characterization that found it.
  auto run = [](double yaw, const GaitConfig& g, Eigen::Quaterniond* q0, Eigen::Quaterniond* q1) {
    SimRig rig(at_stack_latency(1));
    ModelQExecutor ex(rig.object_model(), g);
    EXPECT_EQ(rig.grasp(ex).status, Status::kDone);
    EXPECT_EQ(rig.act(ex, {Mode::kRotZ, yaw * kDeg}).status, Status::kDone);
    *q0 = to_eigen(rig.sim().object_state().pose.orientation);
    const StepResult s = rig.act(ex, {Mode::kRotX, 90 * kDeg});
    *q1 = to_eigen(rig.sim().object_state().pose.orientation);
    EXPECT_TRUE(s.status == Status::kDone || rig.sim().dropped()) << s.failure;
    return !rig.sim().dropped();
  };
  Eigen::Quaterniond q0, q1;
  for (const double yaw : {40.0, -40.0}) {
    EXPECT_TRUE(run(yaw, GaitConfig{}, &q0, &q1)) << yaw;
    // Square to the hand again and rolled 90 deg about hand x: the yaw is undone.
    const Eigen::Quaterniond back = Eigen::Quaterniond(Eigen::AngleAxisd(-yaw * kDeg, Eigen::Vector3d::UnitZ())) * q0;
    EXPECT_NEAR(relative_twists(q1, back).x(), 90 * kDeg, 5 * kDeg) << yaw;
    EXPECT_LT(q1.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitX())) * back),
              6 * kDeg) << yaw;
  }
  GaitConfig never;
  never.palm_back_before_take = 10.0;  // 3-4 take the cube where it is
  EXPECT_FALSE(run(40.0, never, &q0, &q1)) << "the take 40 deg off square no longer drops the cube: retune the test";
}

// A y or z step right after a yaw that left the palm 44 deg from zero: 3-4 would take a cube 44 deg off
// square to them, and dropped it as 1-2 let go (5 of 40 random mode sequences). The palm turns back
// first with 1-2 pinching, as for a roll, and the step is made with the yaw undone.
TEST(ModesSim, ATranslationWithThePalmFarFromZeroTurnsItBackFirst) {
  auto run = [](Mode m, double mag, const GaitConfig& g, Eigen::Vector3d* moved) {
    SimRig rig(at_stack_latency(16));
    ModelQExecutor ex(rig.object_model(), g);
    EXPECT_EQ(rig.grasp(ex).status, Status::kDone);
    EXPECT_EQ(rig.act(ex, {Mode::kRotZ, -44 * kDeg}).status, Status::kDone);
    const auto s0 = rig.sim().object_state().pose.position;
    const StepResult s = rig.act(ex, {m, mag});
    const auto s1 = rig.sim().object_state().pose.position;
    *moved = Eigen::Vector3d(s1[0] - s0[0], s1[1] - s0[1], s1[2] - s0[2]);
    EXPECT_TRUE(s.status == Status::kDone || rig.sim().dropped()) << s.failure;
    return !rig.sim().dropped();
  };
  Eigen::Vector3d d;
  ASSERT_TRUE(run(Mode::kTransY, 0.003, GaitConfig{}, &d));
  EXPECT_NEAR(d.y(), 0.003, 0.0015);
  ASSERT_TRUE(run(Mode::kTransZ, 0.003, GaitConfig{}, &d));
  EXPECT_NEAR(d.z(), 0.003, 0.0015);
  GaitConfig never;
  never.palm_back_before_take = 10.0;  // 3-4 take the cube where it is
  EXPECT_FALSE(run(Mode::kTransY, 0.003, never, &d)) << "the take 44 deg off square no longer drops the cube: retune the test";
}

// Four z steps of -5 mm in a row: from about 10 mm below the settled height the next lowering slid the
// cube out of 3-4's hold (seeds 1-3). The target is clamped z_min_below_settle below it; the step ends
// short there, the cube held.
TEST(ModesSim, LoweringStopsAtTheDeepestSafeHeight) {
  const std::vector<std::pair<Mode, double>> down(4, {Mode::kTransZ, -0.005});
  const CharacterizeResult r = run_sequence("cube", 1, GaitConfig{}, down);
  EXPECT_EQ(r.drops, 0);
  double total = 0.0;
  for (const auto& st : r.steps) {
    EXPECT_TRUE(st.ok) << st.failure;
    total += st.achieved;
  }
  EXPECT_LT(total, -0.009);
  EXPECT_GT(total, -(GaitConfig{}.z_min_below_settle + 0.0015));
  GaitConfig off;
  off.z_min_below_settle = 1.0;
  EXPECT_EQ(run_sequence("cube", 1, off, down).drops, 1) << "lowered further, the cube no longer drops: retune the test";
}

// The truck's pinch drifted 11.7 mm along 1-2's axle (x) in a settle; 3-4 then took it off centre for a
// z step and it pivoted out of the hand. The step is refused before 3-4 take it, the truck held.
TEST(ModesSim, ATranslationOfAnObjectFarOffCentreAlongTheAxleIsRefused) {
  auto run = [](double max_offset) {
    GaitConfig g = gait_for("truck");
    g.take_max_offset = max_offset;
    return run_sequence("truck", 8, g,
                        {{Mode::kTransY, -0.002}, {Mode::kTransZ, 0.005}, {Mode::kRotZ, 45 * kDeg}, {Mode::kTransZ, 0.002}});
  };
  const CharacterizeResult r = run(gait_for("truck").take_max_offset);
  ASSERT_EQ(r.steps.size(), 4u);
  EXPECT_EQ(r.drops, 0);
  EXPECT_FALSE(r.steps[3].ok);
  EXPECT_NE(r.steps[3].failure.find("off centre along 1-2's axle (x)"), std::string::npos) << r.steps[3].failure;
  EXPECT_EQ(run(1.0).drops, 1) << "taken off centre, the truck no longer drops: retune the test";
}

// A roll swung from 14 mm off the axle leaves the cube hanging about 16 mm below it (as a pushed roll
// did in scripts/fig9b.sh --seed 6 at 1.5 times the pushes). 3-4's pads meet it there near its top
// edges: taken for a z step, it slid out of their hold. The step fails before 1-2 let go, both pairs
// holding.
TEST(ModesSim, ATakeOfACubeHangingFarBelowTheAxleIsRefused) {
  auto run = [](double max_depth) {
    GaitConfig g;
    g.swing_radius = 0.014;
    g.take_max_depth = max_depth;
    return run_sequence("cube", 1, g, {{Mode::kRotX, 90 * kDeg}, {Mode::kTransZ, 0.002}});
  };
  const CharacterizeResult r = run(GaitConfig{}.take_max_depth);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_TRUE(r.steps[0].ok) << r.steps[0].failure;
  EXPECT_EQ(r.drops, 0);
  EXPECT_FALSE(r.steps[1].ok);
  EXPECT_NE(r.steps[1].failure.find("below the pinch axle"), std::string::npos) << r.steps[1].failure;
  EXPECT_EQ(run(0.0).drops, 1) << "taken that deep, the cube no longer drops: retune the test";
}

// A roll that lands off square (here 22 deg: the landing band keeps such landings) leaves the cube
// hanging tilted about the pinch axle; a yaw from that hang would hand it to 3-4 at the palm limit, where
// they cannot square it, and they dropped it. The yaw settles first (squaring it) instead.
TEST(ModesSim, AYawAfterARollLeftOffSquareSettlesFirst) {
  auto run = [](double max_tilt) {
    GaitConfig g;
    g.yaw_hang_max_tilt = max_tilt;
    if (max_tilt > 1.0) g.regrasp_max_tilt_taken = 10.0;  // off too: it would catch the take and resettle
    return run_sequence("cube", 6, g, {{Mode::kRotX, 25 * kDeg}, {Mode::kRotZ, -90 * kDeg}});
  };
  const CharacterizeResult r = run(GaitConfig{}.yaw_hang_max_tilt);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_GT(std::abs(r.steps[0].achieved), 15 * kDeg) << "the roll should land off square for this test";
  EXPECT_EQ(r.drops, 0);
  EXPECT_TRUE(r.steps[1].ok) << r.steps[1].failure;
  EXPECT_NEAR(r.steps[1].achieved, -90 * kDeg, 3 * kDeg);
  // Without the check (any tilt may yaw from the hang) and without the one after 3-4's close at the palm
  // limit (regrasp_max_tilt_taken), the same yaw drops the cube.
  EXPECT_EQ(run(10.0).drops, 1);
}

// A yaw from a roll's hang skips the settle only if the cube's yaw off square to 1-2 leaves the slip at
// the palm limit clear of 45 deg. That residual is judged against the palm, not the hand: after a palm
// stroke of -7 deg the cube is 7 deg off square to the hand but square to 1-2, and a +66 deg yaw goes
// without a settle (against the hand it settled first; and a cube 7 deg off square to 1-2 but square
// to the hand passed, and dropped at the slip: scripts/fig9b.sh --seed 10).
TEST(ModesSim, AYawFromTheHangJudgesTheCubeOffSquareToOneTwo) {
  SimRig rig(at_stack_latency(1));
  ModelQExecutor ex(rig.object_model(), GaitConfig{});
  std::vector<std::string> trace;
  ex.set_trace([&trace](const std::string& t) { trace.push_back(t); });
  ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
  ASSERT_EQ(rig.act(ex, {Mode::kRotX, 90 * kDeg}).status, Status::kDone);
  ASSERT_EQ(rig.act(ex, {Mode::kRotZ, -7 * kDeg}).status, Status::kDone);
  trace.clear();
  const Eigen::Quaterniond q0 = to_eigen(rig.sim().object_state().pose.orientation);
  const StepResult s = rig.act(ex, {Mode::kRotZ, 66 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_FALSE(rig.sim().dropped());
  bool judged = false;
  for (const std::string& t : trace) {
    if (t.find("yaw from the hang") == std::string::npos) continue;
    judged = true;
    EXPECT_NE(t.find("no settle"), std::string::npos) << t;
  }
  EXPECT_TRUE(judged);
  EXPECT_NEAR(relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q0).z(), 66 * kDeg, 5 * kDeg);
}

// A roll torque during a yaw stroke swings the cube on 1-2's nearly torsion-free axle, far off square;
// 3-4 cannot take it so for the regrasp (the take dropped it: scripts/fig9b.sh --seed 19). Without a
// resettle (regrasp_tilt_resettles 0) the yaw then fails before the take with 1-2 still pinching, and
// the cube stays in the hand (regrasp_max_tilt).
TEST(ModesSim, AYawDoesNotHandOverACubePushedFarOffSquare) {
  auto run = [](double max_tilt, bool* dropped) {
    SimRig rig(at_stack_latency(1));
    GaitConfig g;
    g.regrasp_max_tilt = max_tilt;
    g.regrasp_tilt_resettles = 0;
    g.regrasp_max_tilt_taken = 10.0;  // this test is of the check before the take
    ModelQExecutor ex(rig.object_model(), g);
    EXPECT_EQ(rig.grasp(ex).status, Status::kDone);
    bool pushed = false;
    const StepResult s =
        rig.act(ex, {Mode::kRotZ, 90 * kDeg}, 40.0, roll_push_in(rig, "yaw: palm to the limit", 0.005, &pushed));
    EXPECT_TRUE(pushed);
    rig.idle(ex, 1.0);
    *dropped = rig.sim().dropped();
    return s;
  };
  bool dropped = true;
  const StepResult s = run(GaitConfig{}.regrasp_max_tilt, &dropped);
  EXPECT_EQ(s.status, Status::kFailed);
  EXPECT_NE(s.failure.find("3-4 cannot take it for the regrasp"), std::string::npos) << s.failure;
  EXPECT_FALSE(dropped);
  // Without the check (a limit nothing exceeds) the take drops it.
  run(10.0, &dropped);
  EXPECT_TRUE(dropped) << "the take of the pushed cube no longer drops it: retune the test";
}

// A swing that lands well off the square it aimed at (forced here by a swing gain that is wrong and not
// learned) is squared by 3-4 while 1-2 keep pinching: no re-grasp by 1-2 after the swing.
TEST(ModesSim, RollLandingOffSquareIsSquaredInThePinch) {
  RigConfig rc;
  rc.seed = 11;
  SimRig rig(rc);
  GaitConfig gc;
  gc.swing_gain = 0.80;  // asks about 112 deg for 90: lands 10-15 deg past the square
  gc.swing_gain_learn_rate = 0.0;
  ModelQExecutor ex(rig.object_model(), gc);
  std::vector<std::string> trace;
  ex.set_trace([&trace](const std::string& s) { trace.push_back(s); });
  ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
  const Eigen::Quaterniond q0 = to_eigen(rig.sim().object_state().pose.orientation);
  const double t0 = rig.sim().time();
  trace.clear();
  const StepResult s = rig.act(ex, {Mode::kRotX, 90 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_FALSE(rig.sim().dropped());
  bool swung = false, squared = false, opened_after_swing = false;
  for (const std::string& t : trace) {
    if (t.find("end roll: swung") != std::string::npos) swung = true;
    if (t.find("squared in the pinch") != std::string::npos) squared = true;
    if (swung && t.find("end 1-2 open") != std::string::npos) opened_after_swing = true;
  }
  EXPECT_TRUE(swung);
  EXPECT_TRUE(squared);
  EXPECT_FALSE(opened_after_swing);
  const Eigen::Vector3d tw = relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q0);
  EXPECT_NEAR(tw.x(), 90 * kDeg, 3 * kDeg);
  EXPECT_LE(rig.sim().time() - t0, 8.0);
}

// The swing gain (landed / asked) is learned from where the object lands once 1-2 pinch fully again,
// which is what the next swing's aim is judged by, not from where the swing first came to rest: a swing
// can stall on the axle's static torsion short of under the axle (59-63 of 91-100 deg asked), and the
// full re-pinch then carries it on by 25-30 deg; learning from the stall once dropped the gain to 0.79
// and the next swings the other way overshot by 15 deg. Checked against truth, at the stack's latency.
TEST(ModesSim, TheSwingGainIsLearnedFromTheLanding) {
  SimRig rig(at_stack_latency(16));
  ModelQExecutor ex(rig.object_model(), GaitConfig{});
  Eigen::Quaterniond q_start = Eigen::Quaterniond::Identity();
  double learned = 0.0;
  std::vector<double> learned_minus_truth;
  ex.set_trace([&](const std::string& t) {
    const Eigen::Quaterniond q = to_eigen(rig.sim().object_state().pose.orientation);
    if (t.find("end roll: swing start") != std::string::npos) q_start = q;
    const size_t g = t.find(": gain ->");
    if (t.find("swing asked") != std::string::npos && g != std::string::npos) {
      learned = std::stod(t.substr(t.rfind(' ', g - 1) + 1)) * kDeg;
    }
    if (t.find("end roll: re-pinched after") != std::string::npos) {
      learned_minus_truth.push_back(learned - twist_angle(q * q_start.inverse(), Eigen::Vector3d::UnitX()));
    }
  });
  ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
  for (const double a : {90.0, 90.0, 90.0, -90.0, -90.0}) {
    const StepResult s = rig.act(ex, {Mode::kRotX, a * kDeg});
    ASSERT_EQ(s.status, Status::kDone) << s.failure;
  }
  EXPECT_FALSE(rig.sim().dropped());
  ASSERT_EQ(learned_minus_truth.size(), 5u);
  // (Learned from the stall instead, the fourth swing here is 30 deg off where it landed.)
  for (const double d : learned_minus_truth) EXPECT_LT(std::abs(d), 3.0 * kDeg);
}

// Before a swing, 1-2 open only to the pre-approach position (short of the last light pinch's stop)
// while the object has turned only about the pinch axle since that pinch: the second swing of a 180 deg
// roll. After a yaw they open fully again (the object has turned about z, so its extent along the axle
// may differ, and the palm is off zero; swing_angle, which that test uses, is checked in Angles).
TEST(ModesSim, ASecondSwingOpensOnlyToThePreApproach) {
  Trial r(5);
  std::vector<std::string> trace;
  r.ex->set_trace([&trace](const std::string& t) { trace.push_back(t); });
  grasp(r);
  const Eigen::Quaterniond q0 = r.q();
  auto opens = [&trace](std::vector<double>* durations) {
    int partial = 0;
    for (const std::string& t : trace) {
      if (t.find("1-2 open to the pre-approach") != std::string::npos) ++partial;
      const size_t k = t.find("end 1-2 open after ");
      if (k != std::string::npos) durations->push_back(std::stod(t.substr(k + 19)));
    }
    return partial;
  };
  trace.clear();
  StepResult s = r.rig->act(*r.ex, {Mode::kRotX, 180 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  ASSERT_FALSE(r.rig->sim().dropped());
  EXPECT_EQ(r.ex->swings(), 2);
  EXPECT_NEAR(std::abs(relative_twists(r.q(), q0).x()), M_PI, 5 * kDeg);  // +-180 deg alike
  std::vector<double> d;
  EXPECT_EQ(opens(&d), 1);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_GE(d[0], r.ex->config().pair_open_s);  // fully open: no light pinch yet
  EXPECT_LT(d[1], r.ex->config().pair_open_s);  // to the pre-approach
  s = r.rig->act(*r.ex, {Mode::kRotZ, 90 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  trace.clear();
  s = r.rig->act(*r.ex, {Mode::kRotX, 90 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_FALSE(r.rig->sim().dropped());
  d.clear();
  EXPECT_EQ(opens(&d), 0);
  ASSERT_FALSE(d.empty());
  EXPECT_GE(d[0], r.ex->config().pair_open_s);
}

TEST(ModesSim, SphereYawRegraspsHoldAndFingerRoll) {
  // The sphere: hand-overs without a slip (grippy 3-4 contacts from its scene), both ways, then a small
  // roll by 3-4's differential with 1-2 pinching.
  Trial r(4, "sphere");
  grasp(r);
  const Eigen::Quaterniond q0 = r.q();
  StepResult s = r.rig->act(*r.ex, {Mode::kRotZ, 90 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_GE(r.ex->regrasps(), 1);
  EXPECT_NEAR(relative_twists(r.q(), q0).z(), 90 * kDeg, 10 * kDeg);
  s = r.rig->act(*r.ex, {Mode::kRotZ, -90 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_GE(r.ex->regrasps(), 2);
  EXPECT_NEAR(relative_twists(r.q(), q0).z(), 0.0, 10 * kDeg);
  r.rig->idle(*r.ex, 1.0);
  EXPECT_FALSE(r.rig->sim().dropped());
  const Eigen::Quaterniond q1 = r.q();
  s = r.rig->act(*r.ex, {Mode::kRotX, 15 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_NEAR(relative_twists(r.q(), q1).x(), 15 * kDeg, 7.5 * kDeg);
  EXPECT_FALSE(r.rig->sim().dropped());
  EXPECT_GT(r.rig->sim().object_hand_contacts(), 0);
}

// A finger roll that has reached its goal but for a correction stroke, with the sphere crept up the pads
// to where no stroke may start, ends done: it landed -91.8 deg for -90 and was failed ("crept along the
// pads"), which stopped the whole task.
TEST(ModesSim, AFingerRollThatReachedItsGoalIsNotFailedForTheRoomItLacks) {
  SimRig rig(at_stack_latency(1, "sphere"));
  // At the slow release the case was found with (the fast one, finger_roll_release_speed, lands this roll
  // 2.3 deg short, just outside the band).
  GaitConfig gait = gait_for("sphere");
  gait.finger_roll_release_speed = 0.0;
  ModelQExecutor ex(rig.object_model(), gait);
  ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
  ASSERT_EQ(rig.act(ex, {Mode::kRotZ, 90 * kDeg}).status, Status::kDone);
  const Eigen::Quaterniond q0 = to_eigen(rig.sim().object_state().pose.orientation);
  std::vector<std::string> trace;
  ex.set_trace([&](const std::string& m) { trace.push_back(m); });
  const StepResult s = rig.act(ex, {Mode::kRotX, -90 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_NEAR(relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q0).x(), -90 * kDeg,
              ex.config().finger_roll_done_band + 1 * kDeg);
  EXPECT_FALSE(rig.sim().dropped());
  const bool ended_in_the_band = std::any_of(trace.begin(), trace.end(), [](const std::string& m) {
    return m.find("no room for another stroke") != std::string::npos;
  });
  EXPECT_TRUE(ended_in_the_band) << "the case this test is about did not arise (the roll ended otherwise)";
}

// The sphere's rolls creep it up the pads (about 22 mm in a +90 deg roll from the grasp, seed 1); z
// steps down lower it again through 1-2's loosened pinch (three of 5 mm: about 8 mm, seed 1). 3-4's
// slip-controlled lowering, the other objects' z step, stops at its grip floor there: the same steps
// took it less than 1 mm down (the first take lifted it 2.6 mm).
double sphere_z_step_after_a_roll(const GaitConfig& gait, std::vector<std::string>* trace) {
  SimRig rig(at_stack_latency(1, "sphere"));
  ModelQExecutor ex(rig.object_model(), gait);
  EXPECT_EQ(rig.grasp(ex).status, Status::kDone);
  const double z_grasp = rig.sim().object_state().pose.position[2];
  EXPECT_EQ(rig.act(ex, {Mode::kRotX, 90 * kDeg}).status, Status::kDone);
  const double z0 = rig.sim().object_state().pose.position[2];
  EXPECT_GT(z0 - z_grasp, 0.010) << "the roll did not creep the sphere up: the case this test is about did not arise";
  if (trace) ex.set_trace([trace](const std::string& m) { trace->push_back(m); });
  for (int k = 0; k < 3; ++k) {  // as the recovery asks: 5 mm steps, each ending where it got
    const StepResult s = rig.act(ex, {Mode::kTransZ, -0.005});
    EXPECT_NE(s.status, Status::kRunning);
  }
  EXPECT_FALSE(rig.sim().dropped());
  return rig.sim().object_state().pose.position[2] - z0;
}

TEST(ModesSim, ASphereCreptUpThePadsIsLoweredThroughTheLoosenedPinch) {
  std::vector<std::string> trace;
  const double dz = sphere_z_step_after_a_roll(gait_for("sphere"), &trace);
  EXPECT_LT(dz, -0.004) << "lowered " << 1e3 * dz << " mm";
  EXPECT_GT(dz, -0.016) << "lowered " << 1e3 * dz << " mm in three 5 mm steps";
  EXPECT_TRUE(std::any_of(trace.begin(), trace.end(), [](const std::string& m) { return m.find("z sag") != std::string::npos; }));
  GaitConfig old = gait_for("sphere");
  old.z_sag_current = 0.0;
  const double dz_old = sphere_z_step_after_a_roll(old, nullptr);
  EXPECT_GT(dz_old, -0.001) << "3-4's lowering took it " << 1e3 * dz_old << " mm down: the case this test is about is gone";
}

TEST(ModesSim, FromWhereTheGraspLeftItTheSphereIsLoweredBy3And4) {
  // No creep to undo: 1-2 are not loosened (the sag stops 1 mm above the grasp's height); 3-4 take it
  // and lower it to their grip floor, as before the sag existed (about 3 mm), and it is not dropped.
  SimRig rig(at_stack_latency(2, "sphere"));
  ModelQExecutor ex(rig.object_model(), gait_for("sphere"));
  ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
  const double z0 = rig.sim().object_state().pose.position[2];
  std::vector<std::string> trace;
  ex.set_trace([&](const std::string& m) { trace.push_back(m); });
  for (int k = 0; k < 3; ++k) {
    const StepResult s = rig.act(ex, {Mode::kTransZ, -0.005});
    EXPECT_NE(s.status, Status::kRunning);
  }
  const double dz = rig.sim().object_state().pose.position[2] - z0;
  EXPECT_LT(dz, -0.001) << "lowered " << 1e3 * dz << " mm";
  EXPECT_GT(dz, -0.006) << "lowered " << 1e3 * dz << " mm: past 3-4's grip floor";
  EXPECT_FALSE(rig.sim().dropped());
  EXPECT_TRUE(std::none_of(trace.begin(), trace.end(), [](const std::string& m) { return m.find("z sag") != std::string::npos; }));
}

TEST(ModesSim, AFingerRollAtTheCreepBoundEndsShortForTheRecovery) {
  // After a -90 deg yaw a +90 deg roll creeps the sphere to the bound 60-70 deg on (seed 1). It ends
  // there, done and short, so that the controller's recovery can lower it; with the option off it fails.
  for (const bool end_short : {true, false}) {
    SCOPED_TRACE(end_short ? "ending short" : "failing");
    SimRig rig(at_stack_latency(1, "sphere"));
    GaitConfig gait = gait_for("sphere");
    gait.finger_roll_end_short = end_short;
    ModelQExecutor ex(rig.object_model(), gait);
    ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
    ASSERT_EQ(rig.act(ex, {Mode::kRotZ, -90 * kDeg}).status, Status::kDone);
    const Eigen::Quaterniond q0 = to_eigen(rig.sim().object_state().pose.orientation);
    const StepResult s = rig.act(ex, {Mode::kRotX, 90 * kDeg});
    const double turned = relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q0).x();
    EXPECT_FALSE(rig.sim().dropped());
    if (end_short) {
      EXPECT_EQ(s.status, Status::kDone) << s.failure;
      EXPECT_GT(turned, 45 * kDeg);
      EXPECT_LT(turned, 85 * kDeg) << "the roll got there: the case this test is about did not arise";
    } else {
      EXPECT_EQ(s.status, Status::kFailed);
      EXPECT_NE(s.failure.find("crept along the pads"), std::string::npos) << s.failure;
    }
  }
}

// A y step of the sphere with the palm turned keeps its yaw: 3-4 take it as it is (translate_palm_back
// off). Turning the palm back first, 1-2 pinching, took the yaw with it: 20 deg, then 5 mm of y, ended
// 21.7 deg off through the stack.
TEST(ModesSim, TheSphereKeepsItsYawThroughATranslation) {
  SimRig rig(at_stack_latency(4, "sphere"));
  ModelQExecutor ex(rig.object_model(), gait_for("sphere"));
  ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
  ASSERT_EQ(rig.act(ex, {Mode::kRotZ, 20 * kDeg}).status, Status::kDone);
  const auto s0 = rig.sim().object_state();
  const Eigen::Quaterniond q0 = to_eigen(s0.pose.orientation);
  const StepResult s = rig.act(ex, {Mode::kTransY, 0.005});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  const auto s1 = rig.sim().object_state();
  EXPECT_LT(to_eigen(s1.pose.orientation).angularDistance(q0), 5 * kDeg);
  EXPECT_NEAR(s1.pose.position[1] - s0.pose.position[1], 0.005, 0.0025);
  EXPECT_FALSE(rig.sim().dropped());
}

// The sphere rolls the negative way too: each stroke's release is fast enough not to drag it back (at
// 0.45 rad/s a -45 deg roll ended at +5 to +9 deg, the release undoing more than each stroke did).
TEST(ModesSim, TheSpheresNegativeRollIsNotUndoneByTheRelease) {
  SimRig rig(at_stack_latency(2, "sphere"));
  ModelQExecutor ex(rig.object_model(), gait_for("sphere"));
  ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
  const Eigen::Quaterniond q0 = to_eigen(rig.sim().object_state().pose.orientation);
  const StepResult s = rig.act(ex, {Mode::kRotX, -45 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_NEAR(relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q0).x(), -45 * kDeg, 5 * kDeg);
  EXPECT_FALSE(rig.sim().dropped());
}

// The bunny's grasp leaves it nearly upright and near the palm axis: 1-2's pinch is light, so their
// differential does not squeeze it along the axle off its sloped flanks (at the full pinch: 31 mm along x,
// tilted 8.5-9.2 deg, more than any yaw goal allows); a palm yaw then keeps it so.
TEST(ModesSim, TheBunnysLightPinchLeavesItUpright) {
  SimRig rig(at_stack_latency(3, "bunny"));
  ModelQExecutor ex(rig.object_model(), gait_for("bunny"));
  ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
  rig.idle(ex, 0.5);
  auto tilt = [&] {
    const Eigen::Quaterniond q = to_eigen(rig.sim().object_state().pose.orientation);
    return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
  };
  EXPECT_LT(tilt(), 4 * kDeg);
  EXPECT_LT(std::abs(rig.sim().object_state().pose.position[0]), 0.015);
  ASSERT_EQ(rig.act(ex, {Mode::kRotZ, 40 * kDeg}).status, Status::kDone);
  EXPECT_LT(tilt(), 4 * kDeg);
  EXPECT_FALSE(rig.sim().dropped());
}

// The truck under the stack's own pose latency (the tracker publishes 35 ms after capture: 3 frames):
// grasped and held, then a palm-stroke yaw. (Placing it by a controlled slip before the pinch ran away at
// this latency and dropped it before the first action.)
TEST(ModesSim, TruckIsGraspedAtTheTrackersLatencyYawsAndRefusesWhatDropsIt) {
  SimRig rig(at_stack_latency(2, "truck"));
  ModelQExecutor ex(rig.object_model(), gait_for("truck"));
  const StepResult g = rig.grasp(ex);
  ASSERT_EQ(g.status, Status::kDone) << g.failure;
  rig.idle(ex, 1.0);
  ASSERT_FALSE(rig.sim().dropped());
  const Eigen::Quaterniond q0 = to_eigen(rig.sim().object_state().pose.orientation);
  const StepResult s = rig.act(ex, {Mode::kRotZ, 25 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_NEAR(relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q0).z(), 25 * kDeg, 5 * kDeg);
  EXPECT_FALSE(rig.sim().dropped());
  // What its gait cannot do is refused before anything moves (a roll goal dropped it through the stack),
  // and the truck stays where it is, held.
  const Eigen::Quaterniond q1 = to_eigen(rig.sim().object_state().pose.orientation);
  for (const Action a : {Action{Mode::kRotX, 90 * kDeg}, Action{Mode::kRotZ, 40 * kDeg}}) {
    const StepResult r = rig.act(ex, a);
    EXPECT_EQ(r.status, Status::kFailed);
    EXPECT_NE(r.failure.find("not with the truck"), std::string::npos) << r.failure;
  }
  EXPECT_EQ(ex.grasp_state(), GraspState::kPair);
  rig.idle(ex, 1.0);
  EXPECT_LT(to_eigen(rig.sim().object_state().pose.orientation).angularDistance(q1), 1.5 * kDeg);
  EXPECT_FALSE(rig.sim().dropped());
  // Within the palm's range a yaw still goes (25 + 20 deg < 53).
  EXPECT_EQ(rig.act(ex, {Mode::kRotZ, 20 * kDeg}).status, Status::kDone);
  EXPECT_FALSE(rig.sim().dropped());
}

TEST(ModesSim, TranslationsInYAndZ) {
  Trial r(9);
  grasp(r);
  Eigen::Vector3d p0 = r.p();
  StepResult s = r.rig->act(*r.ex, {Mode::kTransY, 0.005});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_NEAR(r.p().y() - p0.y(), 0.005, 0.0025);
  p0 = r.p();
  s = r.rig->act(*r.ex, {Mode::kTransZ, 0.005});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_NEAR(r.p().z() - p0.z(), 0.005, 0.0025);
  p0 = r.p();
  s = r.rig->act(*r.ex, {Mode::kTransZ, -0.008});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_LT(r.p().z() - p0.z(), -0.004);
  EXPECT_FALSE(r.rig->sim().dropped());
  // A rotation afterwards settles the object back under the axle first.
  s = r.rig->act(*r.ex, {Mode::kRotZ, 10 * kDeg});
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_TRUE(r.ex->settled());
  EXPECT_FALSE(r.rig->sim().dropped());
}

// Lowering by a slip down 3-4's pads runs away once their grip is nearly gone, faster than the camera
// sees it. A descent to 10 mm below the start (z +5, +5, then -5 four times, as mode_characterize asks)
// dropped the cube on 4 of 10 mode_characterize seeds before the grip floor (here: seed 3 with
// slip_floor_current = 0). Now lowering stops at the floor, the step ends short, and the cube is held.
TEST(ModesSim, DeepLoweringStopsAtTheGripFloorWithoutADrop) {
  int64_t floor_stops = 0;
  for (uint64_t seed : {1, 2, 3}) {
    Trial r(seed);
    grasp(r);
    const double z0 = r.p().z();
    for (double dz : {0.005, 0.005, -0.005, -0.005, -0.005, -0.005}) {
      const StepResult s = r.rig->act(*r.ex, {Mode::kTransZ, dz});
      ASSERT_FALSE(r.rig->sim().dropped()) << "seed " << seed << " dz " << dz;
      ASSERT_EQ(s.status, Status::kDone) << "seed " << seed << ": " << s.failure;
    }
    EXPECT_LT(r.p().z() - z0, -0.005) << "seed " << seed;  // the acceptance range, at least
    EXPECT_GT(r.p().z() - z0, -0.011) << "seed " << seed;
    floor_stops += r.ex->floor_stops();
    r.rig->idle(*r.ex, 1.0);
    EXPECT_FALSE(r.rig->sim().dropped()) << "seed " << seed;
  }
  EXPECT_GE(floor_stops, 1);  // the floor, not luck, kept it
}

// A z step down that stops at the grip floor regrips (1-2 pinch, 3-4 let go and take afresh, 1-2 open)
// and goes on: the descent of the characterization's z block (20 mm down in one hold) ends deeper than
// with no regrip (seeds 4 and 6: 6.1 and 6.3 mm below the start without, 8.5 and 9.2 with).
TEST(ModesSim, LoweringRegripsAtTheGripFloorAndGoesOn) {
  for (uint64_t seed : {4, 6}) {
    double depth[2] = {0.0, 0.0};
    for (int regrips : {0, 1}) {
      RigConfig rc;
      rc.seed = seed;
      SimRig rig(rc);
      GaitConfig gc;
      gc.z_floor_regrips = regrips;
      ModelQExecutor ex(rig.object_model(), gc);
      int n = 0;
      ex.set_trace([&n](const std::string& t) { n += t.find("at the grip floor: regrip") != std::string::npos; });
      ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
      const double z0 = rig.sim().object_state().pose.position[2];
      for (double dz : {0.005, 0.005, -0.005, -0.005, -0.005, -0.005}) {
        const StepResult s = rig.act(ex, {Mode::kTransZ, dz});
        ASSERT_EQ(s.status, Status::kDone) << "seed " << seed << ": " << s.failure;
        ASSERT_FALSE(rig.sim().dropped()) << "seed " << seed << " regrips " << regrips;
      }
      depth[regrips] = rig.sim().object_state().pose.position[2] - z0;
      EXPECT_GE(ex.floor_stops(), 1) << "seed " << seed;
      EXPECT_EQ(n, regrips) << "seed " << seed;  // at most one regrip per step, and here one in all
      rig.idle(ex, 1.0);
      EXPECT_FALSE(rig.sim().dropped()) << "seed " << seed;
    }
    EXPECT_LT(depth[1], depth[0] - 0.0015) << "seed " << seed;
    EXPECT_GT(depth[1], -0.011) << "seed " << seed;
  }
}


TEST(ModesSim, BadInputsMidRunAreCountedAndTheGraspHolds) {
  Trial r(11);
  grasp(r);
  // An invalid action is refused at once and the grasp holds.
  StepResult s = r.rig->act(*r.ex, {Mode::kRotX, std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(s.status, Status::kFailed);
  EXPECT_NE(s.failure.find("invalid action"), std::string::npos);
  // NaN pose estimates during a yaw stroke are rejected; the stroke completes from the good ones.
  const Eigen::Quaterniond q0 = r.q();
  r.ex->begin_action({Mode::kRotZ, 20 * kDeg}, r.rig->utime(), r.rig->estimate(), r.rig->status());
  PoseEstimate bad = r.rig->estimate();
  bad.position.x() = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 10; ++i) {
    bad.capture_utime = r.rig->utime() + 1;
    r.ex->step(r.rig->utime() + 1000, bad, r.rig->status());
  }
  s = r.rig->run(*r.ex, 10.0);
  EXPECT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_GE(r.ex->rejects().bad_pose, 10);
  EXPECT_NEAR(relative_twists(r.q(), q0).z(), 20 * kDeg, 3 * kDeg);
  r.rig->idle(*r.ex, 1.0);
  EXPECT_FALSE(r.rig->sim().dropped());
}


// A roll torque as the swing begins (0.006 N m for 0.3 s, 1.5 times the Fig. 9b push) slides the cube
// down 1-2's light pinch, and it fell out of it. The swing ends at once for the full re-pinch when the
// cube hangs lower than the swing can take it (swing_slide_catch): it is held, 18-25 mm low (seeds 1-3,
// +0.006 and -0.009 N m; +0.009 N m still drops it).
TEST(ModesSim, ASwingPushedDownTheLightPinchIsCaught) {
  auto run = [](double slide_catch, double torque) {
    SimRig rig(at_stack_latency(1));
    GaitConfig g;
    g.swing_slide_catch = slide_catch;
    ModelQExecutor ex(rig.object_model(), g);
    EXPECT_EQ(rig.grasp(ex).status, Status::kDone);
    bool pushed = false;
    rig.act(ex, {Mode::kRotX, 90 * kDeg}, 40.0, roll_push_in(rig, "roll: swing", torque, &pushed));
    EXPECT_TRUE(pushed);
    rig.idle(ex, 0.5);
    return rig.sim().dropped();
  };
  for (const double torque : {0.006, -0.009}) {
    EXPECT_FALSE(run(GaitConfig{}.swing_slide_catch, torque)) << torque;
    EXPECT_TRUE(run(0.0, torque)) << torque << ": the push no longer drops the cube from the light pinch: retune the test";
  }
}

// A roll torque during a yaw stroke (0.005-0.007 N m for 0.3 s, 1.25-1.75 times the Fig. 9b push) swings
// the cube on 1-2's axle: far off square (the check before the take), or near the next square, which
// 3-4's close then pushes 25 deg off (the check after it; 1-2 opening then dropped the cube). Either way
// the stroke is undone, the cube settled square again and the yaw goes on (regrasp_tilt_resettles):
// seeds 1-3, +0.005, -0.005 and +0.007 N m, all 9 reach 90 deg within 0.4 deg; without, 6 drop.
TEST(ModesSim, APushedYawSettlesAgainAndGoesOn) {
  auto run = [](uint64_t seed, double torque, bool recover, bool* dropped, double min_depth = 0.0) {
    SimRig rig(at_stack_latency(seed));
    GaitConfig g;
    g.resettle_min_depth = min_depth;
    if (!recover) {
      g.regrasp_tilt_resettles = 0;
      g.regrasp_max_tilt_taken = 10.0;
    }
    ModelQExecutor ex(rig.object_model(), g);
    EXPECT_EQ(rig.grasp(ex).status, Status::kDone);
    const Eigen::Quaterniond q0 = to_eigen(rig.sim().object_state().pose.orientation);
    bool pushed = false;
    const StepResult s = rig.act(ex, {Mode::kRotZ, 90 * kDeg}, 40.0, roll_push_in(rig, "yaw: palm to the limit", torque, &pushed));
    EXPECT_TRUE(pushed);
    rig.idle(ex, 0.5);
    *dropped = rig.sim().dropped();
    return std::make_pair(s, relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q0));
  };
  // Seed 2, +0.005 N m: near the next square, pushed off it by the close. Seed 1, +0.007: far off square.
  for (const auto& [seed, torque] : {std::make_pair(uint64_t{2}, 0.005), std::make_pair(uint64_t{1}, 0.007)}) {
    bool dropped = true;
    const auto [s, twist] = run(seed, torque, true, &dropped);
    EXPECT_EQ(s.status, Status::kDone) << seed << ": " << s.failure;
    EXPECT_FALSE(dropped) << seed;
    EXPECT_NEAR(twist.z(), 90 * kDeg, 3 * kDeg) << seed;
    EXPECT_LT(std::hypot(twist.x(), twist.y()), 5 * kDeg) << seed;
  }
  bool dropped = false;
  run(2, 0.005, false, &dropped);
  EXPECT_TRUE(dropped) << "without the check after the close the push no longer drops the cube: retune the test";
  // No resettle of a cube less than resettle_min_depth below the axle (here 10 mm, which every take is):
  // the action fails, the cube held.
  const auto [held, twist] = run(2, 0.005, true, &dropped, 0.010);
  EXPECT_EQ(held.status, Status::kFailed);
  EXPECT_NE(held.failure.find("1-2 do not let go"), std::string::npos) << held.failure;
  EXPECT_FALSE(dropped);
}


// A push as 3-4 let go at a yaw's hand-back swings the cube far round 1-2's axle (here 0.005 N m swings it
// 52 deg; scripts/fig9b.sh --seed 45's 0.004 N m swung it 50). The roll the controller then asks, to the
// next square, is done by the take: 3-4's close squares the cube there. That cycle swings no more
// (roll_done_by_take): 1-2 pinch it afresh where 3-4 hold it, and 3-4 let go; the next yaw settles it
// first. With a swing, its placement lowered the cube in 3-4's hold at the slip limit for 1.8 s, where the
// run's next push (0.5 N down) dropped it.
TEST(ModesSim, ARollThatTheTakeHasDoneSwingsNoMore) {
  auto run = [](uint64_t seed, double done_by_take, bool* swung, double* pushed_roll, double* rolled) {
    SimRig rig(at_stack_latency(seed));
    GaitConfig g;
    g.roll_done_by_take = done_by_take;
    ModelQExecutor ex(rig.object_model(), g);
    EXPECT_EQ(rig.grasp(ex).status, Status::kDone);
    const Eigen::Quaterniond q0 = to_eigen(rig.sim().object_state().pose.orientation);
    bool pushed = false;
    rig.act(ex, {Mode::kRotZ, 90 * kDeg}, 40.0, roll_push_in(rig, "yaw: rest", 0.005, &pushed));
    EXPECT_TRUE(pushed);
    rig.idle(ex, 0.5);
    const Eigen::Quaterniond q1 = to_eigen(rig.sim().object_state().pose.orientation);
    *pushed_roll = relative_twists(q1, q0).x();
    // The controller asks the roll to the next square ahead, from its estimate (here: truth).
    const double ask = std::copysign(M_PI / 2, *pushed_roll) - *pushed_roll;
    *swung = false;
    const StepResult s = rig.act(ex, {Mode::kRotX, ask}, 40.0, [swung](const TickInfo& t) {
      if (t.result.phase == "roll: swing") *swung = true;
    });
    rig.idle(ex, 0.5);
    *rolled = relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q1).x() - ask;
    EXPECT_FALSE(rig.sim().dropped()) << seed;
    if (done_by_take > 0.0 && !*swung) {
      // Pinched where 3-4 held it, the cube does not hang as a swing leaves it: the next yaw settles it
      // first (taken as from a hang, a yaw dropped it at the palm limit: scripts/fig9b.sh --seed 48).
      bool settled = false;
      const Eigen::Quaterniond q2 = to_eigen(rig.sim().object_state().pose.orientation);
      const StepResult y = rig.act(ex, {Mode::kRotZ, 90 * kDeg}, 40.0, [&settled](const TickInfo& t) {
        if (t.result.phase.rfind("settle", 0) == 0) settled = true;
      });
      EXPECT_EQ(y.status, Status::kDone) << y.failure;
      EXPECT_TRUE(settled);
      EXPECT_NEAR(relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q2).z(), 90 * kDeg, 5 * kDeg);
      EXPECT_FALSE(rig.sim().dropped()) << seed;
    }
    return s;
  };
  bool swung = true;
  double pushed_roll = 0.0, miss = 0.0;
  const StepResult s = run(2, GaitConfig{}.roll_done_by_take, &swung, &pushed_roll, &miss);
  ASSERT_EQ(s.status, Status::kDone) << s.failure;
  EXPECT_GT(std::abs(pushed_roll), 30 * kDeg) << "the push no longer swings the cube far: retune the test";
  EXPECT_FALSE(swung) << "pushed " << pushed_roll / kDeg << " deg";
  EXPECT_LT(std::abs(miss), 5 * kDeg);
  run(2, 0.0, &swung, &pushed_roll, &miss);
  EXPECT_TRUE(swung) << "without the check the roll no longer swings: the test shows nothing";
}

Eigen::Vector3d pos_of(SimRig& rig) {
  const auto p = rig.sim().object_state().pose.position;
  return {p[0], p[1], p[2]};
}

// A y translation tilts the cube about x (3-4's differential, ~0.45 deg per mm). A roll then asked to the
// square, with the cube in 3-4's hold 18 mm off the axle, squares it where it is (1-2 pinch lightly, 3-4
// square it, both keep it) instead of swinging it, which hangs it back under the axle and undoes the
// translation (translated_square_current 0: the swing, as any other roll).
TEST(ModesSim, ARollAfterAYTranslationSquaresTheCubeWhereItIs) {
  for (const double current : {GaitConfig{}.translated_square_current, 0.0}) {
    SimRig rig(at_stack_latency(3));
    GaitConfig g;
    g.translated_square_current = current;
    ModelQExecutor ex(rig.object_model(), g);
    ASSERT_EQ(rig.grasp(ex).status, Status::kDone);
    const Eigen::Vector3d p0 = pos_of(rig);
    const Eigen::Quaterniond q0 = to_eigen(rig.sim().object_state().pose.orientation);
    ASSERT_EQ(rig.act(ex, {Mode::kTransY, -0.018}, 20.0).status, Status::kDone);
    rig.idle(ex, 0.3);
    const Eigen::Quaterniond q1 = to_eigen(rig.sim().object_state().pose.orientation);
    const double tilt = relative_twists(q1, q0).x();
    ASSERT_GT(std::abs(tilt), 4 * kDeg) << "the translation no longer tilts the cube: the test shows nothing";
    bool swung = false;
    const StepResult r = rig.act(ex, {Mode::kRotX, -tilt}, 20.0, [&swung](const TickInfo& t) {
      if (t.result.phase == "roll: swing") swung = true;
    });
    rig.idle(ex, 0.3);
    ASSERT_EQ(r.status, Status::kDone) << r.failure;
    EXPECT_FALSE(rig.sim().dropped());
    const Eigen::Vector3d p2 = pos_of(rig);
    const double left = relative_twists(to_eigen(rig.sim().object_state().pose.orientation), q0).x();
    if (current > 0.0) {
      EXPECT_FALSE(swung);
      EXPECT_LT(std::abs(left), 1.5 * kDeg) << "tilted " << tilt / kDeg << " deg";
      EXPECT_NEAR(p2.y() - p0.y(), -0.018, 0.003);  // still translated
      EXPECT_NEAR(p2.z(), p0.z(), 0.003);
    } else {
      EXPECT_TRUE(swung);
      EXPECT_GT(p2.y() - p0.y(), -0.006) << "the swing no longer hangs it back under the axle";
    }
  }
}

}  // namespace
}  // namespace fg::modes
