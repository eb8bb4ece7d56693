// ObjectControl (Alg. 3) against a kinematic stand-in for hand and tracker: a fake mode executor whose
// actions rotate or translate a fake object (under-rotating, with off-axis slop and drift), a tracker
// stand-in with latency and noise, and the real planner service answering plan requests in-process.
#include <gtest/gtest.h>

#include <deque>
#include <random>

#include "fg/common/cube_faces.hpp"
#include "fg/common/geometry.hpp"
#include "fg/controller/object_control.hpp"
#include "fg/modes/model_q_modes.hpp"
#include "fg/planner/service.hpp"

namespace {
using namespace fg;
using CS = fglcm::controller_status_t;
constexpr double kDeg = M_PI / 180.0;
// How long stale inputs are held before the controller stops, us.
const int64_t kHoldUs = static_cast<int64_t>(controller::ControlConfig{}.stale_hold_ms * 1e3);

struct World {
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t{0.0, 0.0, -0.1};
  bool dropped = false;
};

// Executes actions on the World over a few ticks: rotations achieve `efficiency` of the request plus a
// little off-axis rotation; every action drifts the object along y.
class FakeExecutor : public modes::ModeExecutor {
 public:
  FakeExecutor(World* w, double efficiency, double drift_mm) : w_(w), eff_(efficiency), drift_(drift_mm * 1e-3) {}
  void begin_grasp(int64_t, const modes::PoseEstimate&, const modes::MotorStatus&) override { ticks_left_ = 10; }
  void begin_action(const modes::Action& a, int64_t, const modes::PoseEstimate& pose,
                    const modes::MotorStatus&) override {
    EXPECT_TRUE(pose.valid);
    EXPECT_TRUE(std::isfinite(a.magnitude));
    if (no_rolls && a.mode == modes::Mode::kRotX) ++rolls_asked;
    if (no_translations && (a.mode == modes::Mode::kTransY || a.mode == modes::Mode::kTransZ)) ++translations_asked;
    action_ = a;
    ticks_left_ = 6;
    ++actions_;
  }
  modes::StepResult step(int64_t utime, const modes::PoseEstimate& pose, const modes::MotorStatus& motors) override {
    step_times.push_back(utime);
    step_action.push_back(actions_);
    // The executor's clock is one: nothing it is given is from its future.
    EXPECT_LE(pose.capture_utime, utime);
    EXPECT_LE(motors.utime, utime);
    modes::StepResult r;
    r.command.goal_position = {0.1, 0.2, 0.3, 0.0};
    r.command.goal_position[3] = 1e-3 * static_cast<double>(step_times.size());  // a command that moves
    if (--ticks_left_ > 0) return r;
    r.status = modes::Status::kDone;
    if (action_.mode == modes::Mode::kRotZ) {
      w_->r = Eigen::Quaterniond(rot_z(eff_ * action_.magnitude) * rot_y(0.01 * action_.magnitude)) * w_->r;
      w_->t.y() += drift_;
      if (std::fabs(action_.magnitude) > 0.5) ++regrasps_;
    } else if (action_.mode == modes::Mode::kRotX) {
      w_->r = Eigen::Quaterniond(rot_x(eff_ * action_.magnitude)) * w_->r;
      w_->t.y() += drift_;
    } else if (action_.mode == modes::Mode::kTransY) {
      w_->t.y() += trans_eff * action_.magnitude;
      w_->r = Eigen::Quaterniond(rot_x(trans_tilt_per_m * action_.magnitude)) * w_->r;
    } else if (action_.mode == modes::Mode::kTransZ) {
      w_->t.z() += trans_eff * action_.magnitude;
    }
    action_ = {};
    return r;
  }
  modes::MotorCommand hold(const modes::MotorStatus&) const override { return {}; }
  int64_t regrasps() const override { return regrasps_; }
  // With no_rolls, a gait like the truck's: it reaches only the start turned about hand z.
  double reach_distance(const Eigen::Quaterniond& start, const Eigen::Quaterniond& goal,
                        Eigen::Quaterniond* nearest) const override {
    if (!no_rolls) return ModeExecutor::reach_distance(start, goal, nearest);
    const Eigen::Quaterniond d = (goal * start.inverse()).normalized();
    const Eigen::Quaterniond reach = Eigen::Quaterniond(rot_z(2.0 * std::atan2(d.z(), d.w()))) * start;
    if (nearest) *nearest = reach;
    return reach.angularDistance(goal);
  }
  std::string reach_limits() const override { return no_rolls ? "no rolls" : ""; }
  bool rolls_in_place() const override { return !no_rolls; }
  bool has_mode(modes::Mode m) const override {
    if (m == modes::Mode::kRotX) return !no_rolls;
    if (m == modes::Mode::kTransY || m == modes::Mode::kTransZ) return !no_translations;
    return true;
  }
  bool no_rolls = false;
  bool no_translations = false;  // like the duck's and the bunny's gaits
  int rolls_asked = 0;           // roll actions begun with no_rolls
  int translations_asked = 0;    // translations begun with no_translations
  int actions_ = 0;
  double trans_eff = 0.9;           // fraction of a translation achieved
  double trans_tilt_per_m = 0.0;    // roll (rad) a y translation gives the object, per metre
  std::vector<int64_t> step_times;  // the utime of every step() call
  std::vector<int> step_action;     // and the action it stepped (0: the grasp)
  bool acting() const { return action_.mode != modes::Mode::kNone && ticks_left_ > 1; }

 private:
  World* w_;
  double eff_, drift_;
  modes::Action action_;
  int ticks_left_ = 0;
  int64_t regrasps_ = 0;
};

struct Harness {
  World world;
  FakeExecutor* exec = nullptr;
  std::unique_ptr<controller::ObjectControl> dut;
  planner::PlanService planner;
  std::mt19937 rng{3};
  std::deque<fglcm::object_pose_t> in_flight;  // captured, not yet published
  std::optional<fglcm::object_pose_t> newest;
  int64_t newest_capture = 0;  // received at once; usable only at its publish time
  std::optional<fglcm::plan_t> reply;
  int64_t now = 0;
  bool tracker_alive = true;
  bool driver_alive = true;
  bool planner_alive = true;
  int64_t status_utime = 0;
  std::vector<std::string> events;

  Harness(std::vector<controller::Goal> goals, controller::ControlConfig cfg = {}, double eff = 0.8,
          double drift_mm = 0.5) {
    auto e = std::make_unique<FakeExecutor>(&world, eff, drift_mm);
    exec = e.get();
    dut = std::make_unique<controller::ObjectControl>(cfg, std::move(goals), std::move(e));
  }
  fglcm::hand_status_t status() {
    if (driver_alive) status_utime = now;
    fglcm::hand_status_t s{};
    s.utime = status_utime;
    s.driver_state = fglcm::hand_status_t::DRIVER_OK;
    return s;
  }
  // One 60 Hz tick: camera capture (latency 2 ticks, noise 0.3 deg / 0.3 mm), controller, planner.
  controller::TickOutput tick() {
    now += 16667;
    if (tracker_alive) {
      std::normal_distribution<double> n(0.0, 1.0);
      fglcm::object_pose_t p{};
      p.capture_utime = now;
      p.utime = now + 25000;
      const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      quat_to_wxyz(Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * kDeg * n(rng), axis)) * world.r, p.orientation);
      vec_to(world.t + 0.0003 * Eigen::Vector3d(n(rng), n(rng), n(rng)), p.position);
      p.tracking_state = fglcm::object_pose_t::STATE_TRACKING;
      p.quality = 0.9;
      in_flight.push_back(p);
      newest_capture = now;
    }
    while (!in_flight.empty() && in_flight.front().utime <= now) {
      newest = in_flight.front();
      in_flight.pop_front();
    }
    controller::TickInput in;
    in.now_utime = now;
    in.pose = newest;
    in.newest_capture_utime = newest_capture;
    in.status = status();
    in.plan = reply;
    reply.reset();
    auto out = dut->tick(in);
    if (out.plan_request && planner_alive) {
      fglcm::plan_t p;
      planner.handle(*out.plan_request, now, &p);
      reply = p;
    }
    for (auto& e : out.events) events.push_back(e);
    return out;
  }
  bool run(int max_ticks) {
    for (int i = 0; i < max_ticks; ++i) {
      if (tick().finished) return true;
    }
    return false;
  }
  std::string log() const {
    std::string s;
    for (const auto& e : events) s += e + "\n";
    return s;
  }
};

TEST(ObjectControl, ReachesFaceBFromFaceAWithUnderRotatingModes) {
  Harness h({controller::parse_orientation_goal("B")});
  ASSERT_TRUE(h.run(20000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  const double err = h.world.r.angularDistance(cube_face_orientation(1));
  EXPECT_LT(err, 4.0 * kDeg) << h.log();
  EXPECT_GT(h.dut->last_status().n_actions, 3);
  EXPECT_EQ(h.dut->goals_reached(), 1);
}

TEST(ObjectControl, AdaptsSigmaUpWhenModesUnderRotate) {
  controller::ControlConfig cfg;
  cfg.sigma_rz_deg = 5.0;
  cfg.sigma_rx_deg = 5.0;
  cfg.lambda = 0.5;
  Harness h({controller::parse_orientation_goal("0.7071068,0,0,0.7071068")}, cfg, 0.6, 0.0);  // yaw 90
  ASSERT_TRUE(h.run(20000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  // Under-rotation by 40% makes delta < sigma, so sigma_R grows above its initial 5 deg.
  EXPECT_GT(h.dut->last_status().sigma_r, 5.5 * kDeg) << h.log();
}

TEST(ObjectControl, RecoversWhenTheObjectDriftsOffCentre) {
  controller::ControlConfig cfg;
  cfg.recovery_tau_mm = 4.0;
  cfg.sigma_rz_deg = cfg.sigma_rx_deg = 15.0;  // many small actions, each drifting 1.5 mm
  Harness h({controller::parse_orientation_goal("C")}, cfg, 0.9, 1.5);
  ASSERT_TRUE(h.run(40000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  EXPECT_GT(h.dut->last_status().n_recoveries, 0) << h.log();
  // Without recovery 1.5 mm per action would add up far beyond it; with it the object ends within
  // tau_T plus one action's drift.
  EXPECT_GT(h.exec->actions_ * 1.5, 12.0) << h.log();
  EXPECT_LT(std::fabs(h.world.t.y()), 0.004 + 0.0015 + 1e-9);
}

TEST(ObjectControl, TranslatesLastToAPositionGoal) {
  auto goal = controller::parse_orientation_goal("A");
  goal.position = Eigen::Vector3d(0.0, -0.018, -0.1);  // the paper's 1.8 cm along -y
  controller::ControlConfig cfg;
  cfg.center_from_grasp = false;
  cfg.recovery_tau_mm = 30.0;
  Harness h({goal}, cfg);
  ASSERT_TRUE(h.run(20000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  EXPECT_NEAR(h.world.t.y(), -0.018, 0.0035);
}

TEST(ObjectControl, TranslatesByAnOffsetFromWhereTheGraspLeftTheObject) {
  auto goal = controller::parse_orientation_goal("B");
  goal.offset = controller::parse_translation("0,-0.018,0");  // the paper's Fig. 8 task
  controller::ControlConfig cfg;
  cfg.recovery_tau_mm = 30.0;
  Harness h({goal}, cfg);
  const Eigen::Vector3d start = h.world.t;
  ASSERT_TRUE(h.run(40000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  EXPECT_NEAR(h.world.t.y(), start.y() - 0.018, 0.0035) << h.log();
  EXPECT_NEAR(h.world.t.z(), start.z(), 0.0035) << h.log();
  bool resolved = false;
  for (const auto& e : h.events) resolved = resolved || e.find("translation goal: y -18.0 z 0.0 mm") != std::string::npos;
  EXPECT_TRUE(resolved) << h.log();
}

// A translation that tilts the object past tau_r (the simulated Model Q's y translation, ~0.45 deg per
// mm) is followed by one roll of the rest about hand x, asked in place (no plan, no recovery to the
// centre), after the translation went to within tau_t_before_roll_mm: the goal is then reached in both.
// With roll_after_translation off (Alg. 3 as written) the goal ends tilted and the controller says the
// orientation was left off rather than claim it reached.
TEST(ObjectControl, RollsOnceInPlaceWhenTheTranslationLeftTheOrientationOff) {
  auto goal = controller::parse_orientation_goal("B");
  goal.offset = controller::parse_translation("0,-0.018,0");
  for (const bool roll : {true, false}) {
    controller::ControlConfig cfg;
    cfg.recovery_tau_mm = 30.0;
    cfg.roll_after_translation = roll;
    Harness h({goal}, cfg);
    const Eigen::Vector3d start = h.world.t;
    h.exec->trans_tilt_per_m = 8.0 * kDeg / 0.018;
    ASSERT_TRUE(h.run(40000)) << h.log();
    const double off = h.world.r.angularDistance(goal.orientation) / kDeg;
    bool said = false, claimed = false, rolled = false;
    int rolls_after = 0;
    bool translating = false;
    for (const auto& e : h.events) {
      said = said || e.find("the translation left the orientation") != std::string::npos;
      claimed = claimed || e.rfind("goal reached: ", 0) == 0;
      rolled = rolled || e.find("a roll of") != std::string::npos;
      translating = translating || e.find("translating") != std::string::npos;
      if (translating && e.find(": roll ") != std::string::npos) ++rolls_after;
    }
    if (roll) {
      EXPECT_TRUE(h.dut->succeeded()) << h.log();
      EXPECT_LT(off, cfg.tau_r_deg) << h.log();
      EXPECT_TRUE(rolled && claimed) << h.log();
      EXPECT_EQ(rolls_after, 1) << h.log();  // once, and no plan's recovery or rolls after it
      // The translation went to within tau_t_before_roll_mm before the roll (which moves nothing here).
      EXPECT_NEAR(h.world.t.y(), start.y() - 0.018, cfg.tau_t_before_roll_mm * 1e-3 + 0.0005) << h.log();
    } else {
      EXPECT_GT(off, cfg.tau_r_deg) << h.log();
      EXPECT_TRUE(said) << h.log();
      EXPECT_FALSE(claimed || rolled) << h.log();
      EXPECT_EQ(rolls_after, 0) << h.log();
    }
  }
  // Untilted, the same task claims the orientation as before, with no roll after the translation.
  Harness flat({goal}, [] {
    controller::ControlConfig c;
    c.recovery_tau_mm = 30.0;
    return c;
  }());
  ASSERT_TRUE(flat.run(40000)) << flat.log();
  bool reached = false, rolled = false;
  for (const auto& e : flat.events) {
    reached = reached || e.rfind("goal reached: ", 0) == 0;
    rolled = rolled || e.find("a roll of") != std::string::npos;
  }
  EXPECT_TRUE(reached) << flat.log();
  EXPECT_FALSE(rolled) << flat.log();
}

TEST(ObjectControl, RunsAFaceSequence) {
  Harness h(controller::parse_face_sequence("F,A,B,C,D,E,F"));
  h.world.r = cube_face_orientation(5);
  ASSERT_TRUE(h.run(100000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  EXPECT_EQ(h.dut->goals_reached(), 7);
}

TEST(ObjectControl, FlipsAndTurnsWithoutYawingBackAndForth) {
  // A -> F is a 180 deg roll (theta = pi) and F -> A back; A -> quarter yaw has theta = 0. Near both the
  // z-x-z plan is ill-conditioned; merged, each goal takes a handful of actions.
  Harness h(controller::parse_face_sequence("F,A"), {}, 0.95, 0.0);
  ASSERT_TRUE(h.run(40000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  EXPECT_LE(h.dut->last_status().n_actions, 16) << h.log();
  // No large yaw undone by the next action (the ill-conditioned plans alternated +-80 deg).
  double last_yaw = 0.0;
  for (const auto& e : h.events) {
    const auto at = e.find(": yaw ");
    if (at == std::string::npos) {
      if (e.find(": roll ") != std::string::npos) last_yaw = 0.0;
      continue;
    }
    const double yaw = std::stod(e.substr(at + 6));
    EXPECT_FALSE(std::fabs(yaw) > 45 && std::fabs(last_yaw) > 45 && yaw * last_yaw < 0) << e << "\n" << h.log();
    last_yaw = yaw;
  }
}

TEST(ObjectControl, HoldsWithinOneHundredMillisecondsOfAStalePoseAndStopsIfItStaysStale) {
  Harness h({controller::parse_orientation_goal("B")});
  for (int i = 0; i < 120; ++i) h.tick();  // grasped and acting
  ASSERT_NE(h.dut->phase(), CS::PHASE_STOPPED);
  h.tracker_alive = false;  // right after a capture: the worst case; what was in flight still arrives
  const int64_t killed = h.now;
  controller::TickOutput out;
  while (!(out = h.tick()).finished && out.status.phase != CS::PHASE_HOLDING && h.now - killed < 1000000) {
  }
  ASSERT_EQ(out.status.phase, CS::PHASE_HOLDING) << h.log();
  EXPECT_LE(h.now - killed, 100000) << "held after " << (h.now - killed) / 1000 << " ms";
  EXPECT_NE(h.log().find("HOLD: newest pose is"), std::string::npos) << h.log();
  // From the hold on no motion is commanded: the command stands, through the stop.
  const auto held = out.command.goal_position;
  while (!(out = h.tick()).finished && h.now - killed < 2000000) EXPECT_EQ(out.command.goal_position, held);
  EXPECT_EQ(h.dut->stop_reason(), CS::STOP_STALE_POSE) << h.log();
  EXPECT_LE(h.now - killed, 100000 + kHoldUs + 16667) << "stopped after " << (h.now - killed) / 1000 << " ms";
  EXPECT_GE(h.now - killed, kHoldUs) << "stopped after " << (h.now - killed) / 1000 << " ms";
  EXPECT_NE(h.dut->stop_text().find("held the grasp"), std::string::npos) << h.dut->stop_text();
  EXPECT_EQ(h.tick().command.goal_position, held);
  EXPECT_EQ(h.dut->holds(), 1);
}

TEST(ObjectControl, WithNoHoldTimeAStalePoseStopsAtOnce) {
  controller::ControlConfig cfg;
  cfg.stale_hold_ms = 0.0;
  Harness h({controller::parse_orientation_goal("B")}, cfg);
  for (int i = 0; i < 120; ++i) h.tick();
  ASSERT_NE(h.dut->phase(), CS::PHASE_STOPPED);
  h.tracker_alive = false;
  const int64_t killed = h.now;
  while (!h.tick().finished && h.now - killed < 1000000) {
  }
  EXPECT_EQ(h.dut->stop_reason(), CS::STOP_STALE_POSE) << h.log();
  EXPECT_LE(h.now - killed, 100000) << "stopped after " << (h.now - killed) / 1000 << " ms";
  EXPECT_EQ(h.dut->holds(), 0);
}

// The whole machine stalls (every process, as a loaded VM does): no pose and no motor status for 8 ticks,
// several times, during actions. Each stall is held, the paused action resumes where it paused (its clock
// does not jump by the hold), and the task completes.
TEST(ObjectControl, RidesOutStallsOfTheWholeMachine) {
  Harness h(controller::parse_face_sequence("F,A,B,C,D,E,F"));
  for (int stall = 0; stall < 3; ++stall) {
    // Into an action: the fake executor's actions last 6 ticks.
    for (int i = 0; i < 2000 && !h.exec->acting(); ++i) h.tick();
    ASSERT_TRUE(h.exec->acting()) << h.log();
    h.tracker_alive = h.driver_alive = false;
    for (int i = 0; i < 8; ++i) h.tick();
    h.tracker_alive = h.driver_alive = true;
    for (int i = 0; i < 40; ++i) h.tick();
  }
  ASSERT_TRUE(h.run(20000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  EXPECT_EQ(h.dut->goals_reached(), 7);
  EXPECT_EQ(h.dut->holds(), 3) << h.log();
  EXPECT_GT(h.dut->longest_hold_ms(), 20.0);
  EXPECT_LT(h.dut->longest_hold_ms(), 8 * 16.7);
  EXPECT_NE(h.log().find("the action resumes"), std::string::npos) << h.log();
  // The pose ages the controller saw: 0 (each capture arrives at once here) but through the stalls, whose
  // last tick saw the pose captured 8 ticks before.
  EXPECT_EQ(h.dut->pose_age_ms(0.5), 0.0);
  EXPECT_NEAR(h.dut->pose_age_max_ms(), 8 * 16.667, 0.1);
  EXPECT_GE(h.dut->pose_age_ms(1.0), 133.0);
  EXPECT_LE(h.dut->pose_age_ms(1.0), 134.0);
  EXPECT_EQ(Harness({controller::parse_orientation_goal("B")}).dut->pose_age_ms(0.5), -1.0);  // none seen yet
  // Within an action the executor's clock moved on by a tick per step, never by a hold.
  const auto& t = h.exec->step_times;
  int64_t longest = 0;
  for (size_t i = 1; i < t.size(); ++i) {
    if (h.exec->step_action[i] == h.exec->step_action[i - 1]) longest = std::max(longest, t[i] - t[i - 1]);
  }
  EXPECT_LE(longest, 16667 + 1000) << "the executor's clock jumped " << longest / 1000 << " ms";
}

TEST(ObjectControl, StopsWhenTheMotorStatusStaysStale) {
  Harness h({controller::parse_orientation_goal("B")});
  for (int i = 0; i < 120; ++i) h.tick();
  ASSERT_NE(h.dut->phase(), CS::PHASE_STOPPED);
  h.driver_alive = false;
  const int64_t silent = h.now;
  controller::TickOutput out;
  bool held = false;
  while (!(out = h.tick()).finished && h.now - silent < 2000000) held = held || out.status.phase == CS::PHASE_HOLDING;
  EXPECT_TRUE(held) << h.log();
  EXPECT_EQ(h.dut->stop_reason(), CS::STOP_DRIVER_FAULT) << h.log();
  EXPECT_NE(h.dut->stop_text().find("motor status"), std::string::npos) << h.dut->stop_text();
  EXPECT_LE(h.now - silent, 100000 + kHoldUs + 2 * 16667);
}

// A goal the modes cannot reach (here every action comes undone): the controller stops and says so instead
// of looping until the task time limit.
TEST(ObjectControl, StopsWhenRotationsMakeNoProgress) {
  Harness h({controller::parse_orientation_goal("B")}, controller::ControlConfig{}, 0.0);
  h.run(20000);
  EXPECT_EQ(h.dut->phase(), CS::PHASE_STOPPED) << h.log();
  EXPECT_EQ(h.dut->stop_reason(), CS::STOP_NO_PROGRESS) << h.log();
  EXPECT_LE(h.dut->last_status().n_actions, 12) << h.log();
  EXPECT_NE(h.log().find("no progress toward the goal in 10 rotations"), std::string::npos) << h.log();
  // The default goal still goes through.
  Harness ok({controller::parse_orientation_goal("B")});
  ASSERT_TRUE(ok.run(20000));
  EXPECT_EQ(ok.dut->phase(), CS::PHASE_DONE) << ok.log();
}

// Translations that no longer move the object (a sphere at its grip floor was sent down 460 times)
// stop the controller after no_progress_actions of them, in recovery and in the translate phase.
TEST(ObjectControl, StopsWhenTranslationsMakeNoProgress) {
  controller::ControlConfig cfg;
  cfg.recovery_tau_mm = 4.0;
  cfg.sigma_rz_deg = cfg.sigma_rx_deg = 15.0;
  Harness rec({controller::parse_orientation_goal("C")}, cfg, 0.9, 1.5);
  rec.exec->trans_eff = 0.0;
  rec.run(40000);
  EXPECT_EQ(rec.dut->stop_reason(), CS::STOP_NO_PROGRESS) << rec.log();
  EXPECT_GT(rec.dut->last_status().n_recoveries, 0) << rec.log();
  EXPECT_NE(rec.log().find("no progress in 10 translations"), std::string::npos) << rec.log();

  auto goal = controller::parse_orientation_goal("A");
  goal.position = Eigen::Vector3d(0.0, -0.018, -0.1);
  Harness tr({goal});
  tr.exec->trans_eff = 0.0;
  tr.run(40000);
  EXPECT_EQ(tr.dut->stop_reason(), CS::STOP_NO_PROGRESS) << tr.log();
  EXPECT_LE(tr.dut->last_status().n_actions, 12) << tr.log();
  EXPECT_NE(tr.log().find("no progress in 10 translations (best 17."), std::string::npos) << tr.log();
}

TEST(ObjectControl, RidesOutThreeMissedFrames) {
  Harness h({controller::parse_orientation_goal("B")});
  for (int i = 0; i < 120; ++i) h.tick();
  ASSERT_NE(h.dut->phase(), CS::PHASE_STOPPED);
  for (int gap = 0; gap < 3; ++gap) {  // a busy machine: the tracker skips three frames, then goes on
    h.tracker_alive = false;
    for (int i = 0; i < 3; ++i) h.tick();
    h.tracker_alive = true;
    for (int i = 0; i < 30; ++i) h.tick();
  }
  EXPECT_NE(h.dut->phase(), CS::PHASE_STOPPED) << h.log();
  EXPECT_NE(h.dut->stop_reason(), CS::STOP_STALE_POSE) << h.log();
}

TEST(ObjectControl, StopsOnPlannerSilenceLostTrackAndDriverFault) {
  {
    Harness h({controller::parse_orientation_goal("B")});
    h.planner_alive = false;
    h.run(2000);
    EXPECT_EQ(h.dut->stop_reason(), CS::STOP_PLANNER_SILENT) << h.log();
  }
  {
    Harness h({controller::parse_orientation_goal("B")});
    for (int i = 0; i < 60; ++i) h.tick();
    // A lost track holds the grasp while the tracker re-acquires; if it does not within stale_hold_ms, stop.
    const int64_t lost_at = h.now;
    bool held = false;
    for (int i = 0; i < 120; ++i) {
      controller::TickInput in;
      in.now_utime = h.now += 16667;
      fglcm::object_pose_t lost = *h.newest;
      lost.utime = lost.capture_utime = in.now_utime;
      lost.tracking_state = fglcm::object_pose_t::STATE_LOST;
      in.pose = lost;
      in.status = h.status();
      const auto out = h.dut->tick(in);
      held = held || out.status.phase == CS::PHASE_HOLDING;
      if (out.finished) break;
    }
    EXPECT_TRUE(held);
    EXPECT_EQ(h.dut->stop_reason(), CS::STOP_LOST_TRACK);
    EXPECT_GE(h.now - lost_at, kHoldUs);
    EXPECT_LE(h.now - lost_at, kHoldUs + 2 * 16667);
  }
  {
    Harness h({controller::parse_orientation_goal("B")});
    for (int i = 0; i < 60; ++i) h.tick();
    controller::TickInput in;
    in.now_utime = h.now + 16667;
    in.pose = h.newest;
    in.status = h.status();
    in.status->utime = in.now_utime;
    in.status->driver_state = fglcm::hand_status_t::DRIVER_FAULT;
    EXPECT_TRUE(h.dut->tick(in).finished);
    EXPECT_EQ(h.dut->stop_reason(), CS::STOP_DRIVER_FAULT);
  }
}

TEST(ObjectControl, StopsWhenTheObjectLeavesTheHand) {
  Harness h({controller::parse_orientation_goal("B")});
  for (int i = 0; i < 60; ++i) h.tick();
  h.world.t.z() -= 0.08;  // it fell
  h.run(100);
  EXPECT_EQ(h.dut->stop_reason(), CS::STOP_DROP) << h.log();
}

// A goal the mode library cannot leave the object held in is refused when the controller is made,
// naming the nearest orientation it can; faces, and any goal with refuse_unholdable_goals off, are not.
TEST(ObjectControl, RefusesAGoalTheCubeCannotBeHeldIn) {
  auto make = [](const controller::ControlConfig& cfg, const std::string& goal, double roll_band = 0.0) {
    modes::ModelQModesConfig mc = modes::model_q_config_for("cube");
    mc.gait.goal_roll_band = roll_band;
    return controller::ObjectControl(cfg, {controller::parse_orientation_goal(goal)}, modes::make_model_q_executor(mc));
  };
  auto text = [](const Eigen::Quaterniond& q) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.9f,%.9f,%.9f,%.9f", q.w(), q.x(), q.y(), q.z());
    return std::string(buf);
  };
  const std::string odd = "0.17787,-0.86591,-0.20817,0.41860";  // 51.0 deg from any held orientation
  try {
    make({}, odd);
    ADD_FAILURE() << "no refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be held"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("51.0 deg"), std::string::npos) << e.what();
  }
  for (const char* face : {"A", "B", "C", "D", "E", "F"}) EXPECT_NO_THROW(make({}, face)) << face;
  // Face B yawed 30 deg: held. Rolled 10 deg about hand x as well: held only with a goal roll band.
  const Eigen::Quaterniond yawed =
      Eigen::Quaterniond(Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ())) * cube_face_orientation(1);
  const Eigen::Quaterniond rolled = Eigen::Quaterniond(Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ())) *
                                    Eigen::Quaterniond(Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitX())) *
                                    cube_face_orientation(1);
  EXPECT_NO_THROW(make({}, text(yawed)));
  EXPECT_THROW(make({}, text(rolled)), std::invalid_argument);
  EXPECT_NO_THROW(make({}, text(rolled), 0.28));
  controller::ControlConfig off;
  off.refuse_unholdable_goals = false;
  EXPECT_NO_THROW(make(off, odd));
  // An object with no faces to square can be held at any orientation.
  EXPECT_NO_THROW(controller::ObjectControl({}, {controller::parse_orientation_goal(odd)},
                                            modes::make_model_q_executor(modes::model_q_config_for("sphere"))));
}

// A translation ends with the cube in 3-4's hold, square to their pads (the palm turned back first), so
// a goal with one must be square to the hand: a 30 deg yawed face is refused with a translation, named
// with the nearest square orientation, and accepted without one (or with one within tau_t); a face
// with one, the sphere (no square), and any goal with refuse_unholdable_goals off are accepted.
TEST(ObjectControl, RefusesAGoalWhoseTranslationWouldLoseItsOrientation) {
  const Eigen::Quaterniond yawed =
      Eigen::Quaterniond(Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ())) * cube_face_orientation(1);
  auto make = [](const std::string& object, const Eigen::Quaterniond& q, const char* translate,
                 const controller::ControlConfig& cfg = {}) {
    controller::Goal g;
    g.orientation = q;
    g.label = "g";
    if (translate) g.offset = controller::parse_translation(translate);
    return controller::ObjectControl(cfg, {g}, modes::make_model_q_executor(modes::model_q_config_for(object)));
  };
  try {
    make("cube", yawed, "0,-0.018,0");
    ADD_FAILURE() << "no refusal";
  } catch (const std::invalid_argument& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("goal 1 (g) has a translation, which loses its orientation"), std::string::npos) << why;
    EXPECT_NE(why.find("30.0 deg from it"), std::string::npos) << why;
    EXPECT_NE(why.find("square to the hand"), std::string::npos) << why;
  }
  EXPECT_THROW(make("cube", yawed, "0,0,0.004"), std::invalid_argument);  // z too
  EXPECT_NO_THROW(make("cube", yawed, nullptr));
  EXPECT_NO_THROW(make("cube", yawed, "0,0.001,0.001"));  // within tau_t: no translation is made
  EXPECT_NO_THROW(make("cube", cube_face_orientation(1), "0,-0.018,0"));
  const Eigen::Quaterniond squared = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())) * cube_face_orientation(3);
  EXPECT_NO_THROW(make("cube", squared, "0,0.01,0"));
  EXPECT_NO_THROW(make("sphere", yawed, "0,-0.018,0"));
  controller::ControlConfig off;
  off.refuse_unholdable_goals = false;
  EXPECT_NO_THROW(make("cube", yawed, "0,-0.018,0", off));
}

// A gait without rolls aims at the nearest orientation it reaches from the estimate (turned about hand
// z): a yaw goal 30 deg away, the object tilted 6 deg about hand y by the grasp, is only yawed (planned
// to the goal, the z-x-z plan starts with a yaw of about 90 deg and then rolls), and the controller
// stops once the tilt is all that is left, saying so; tilted 4 deg (past tau_r, within reach_tau_r) it
// ends the goal as reached as near as the gait reaches, and says that; tilted 1 deg, it reaches the goal.
TEST(ObjectControl, AGaitWithoutRollsOnlyYawsTowardTheGoal) {
  controller::Goal goal;
  goal.orientation = Eigen::Quaterniond(rot_z(30 * kDeg));
  goal.label = "yaw 30";
  for (const double tilt : {6.0, 4.0, 1.0}) {
    Harness h({goal});
    h.exec->no_rolls = true;
    h.world.r = Eigen::Quaterniond(rot_y(tilt * kDeg));
    ASSERT_TRUE(h.run(40000)) << h.log();
    EXPECT_EQ(h.exec->rolls_asked, 0) << tilt << "\n" << h.log();
    const Eigen::Quaterniond d = (goal.orientation * h.world.r.inverse()).normalized();
    EXPECT_LT(std::abs(2.0 * std::atan2(d.z(), d.w())), 3.0 * kDeg) << tilt << "\n" << h.log();  // yawed there
    const bool near_said = h.log().find("goal reached as near as the gait reaches") != std::string::npos;
    if (tilt > 5.0) {
      EXPECT_EQ(h.dut->stop_reason(), CS::STOP_PLANNER_ERROR) << h.log();
      EXPECT_NE(h.log().find("is out of the gait's reach (no rolls)"), std::string::npos) << h.log();
    } else {
      EXPECT_TRUE(h.dut->succeeded()) << tilt << "\n" << h.log();
      EXPECT_EQ(near_said, tilt > 3.0) << tilt << "\n" << h.log();
    }
  }
}

// A roll of a few degrees left after a 90 deg roll, with a yaw after it: the z-x-z plan's first yaw only
// lines the roll's axis up with hand x, and its size and sign follow the estimate's noise. Taken, each
// replan asked a new yaw of 1.5-7 deg of either sign and the roll never came (no progress); the roll
// goes first now, and the goal is reached in a few actions.
TEST(ObjectControl, ASmallRollIsNotLostInYawsThatLineItsAxisUp) {
  controller::ControlConfig cfg;
  cfg.recovery_tau_mm = 30.0;
  Harness h({controller::parse_orientation_goal("C")}, cfg, 0.8, 0.0);
  ASSERT_TRUE(h.run(40000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  EXPECT_LE(h.dut->last_status().n_actions, 6) << h.log();
  EXPECT_NEAR(controller::ObjectControl::reorder_error(0.1, 0.06), 0.006, 2e-4);  // about |psi theta|
  EXPECT_NEAR(controller::ObjectControl::reorder_error(0.5, 0.0), 0.0, 1e-12);
  cfg.reorder_tol_deg = 0.0;  // the plan as it comes: no progress
  Harness old({controller::parse_orientation_goal("C")}, cfg, 0.8, 0.0);
  old.run(40000);
  EXPECT_FALSE(old.dut->succeeded()) << old.log();
}

// A gait without translations (the duck's, the bunny's) is never asked for a recovery: the controller
// says once that it has none and goes on orienting; a goal with a translation is refused up front.
TEST(ObjectControl, AGaitWithoutTranslationsIsNotAskedToRecover) {
  controller::ControlConfig cfg;
  cfg.recovery_tau_mm = 2.0;
  Harness h({controller::parse_face_sequence("B,C")}, cfg, 0.9, 1.5);  // 1.5 mm of drift per rotation
  h.exec->no_translations = true;
  ASSERT_TRUE(h.run(60000)) << h.log();
  EXPECT_TRUE(h.dut->succeeded()) << h.log();
  EXPECT_EQ(h.exec->translations_asked, 0) << h.log();
  EXPECT_EQ(h.dut->last_status().n_recoveries, 0) << h.log();
  EXPECT_NE(h.log().find("no recovery, the gait has no translations"), std::string::npos) << h.log();
  auto goal = controller::parse_orientation_goal("B");
  goal.offset = controller::parse_translation("0,0,0.005");
  auto e = std::make_unique<FakeExecutor>(nullptr, 1.0, 0.0);
  e->no_translations = true;
  EXPECT_THROW(controller::ObjectControl({}, {goal}, std::move(e)), std::invalid_argument);
}

// The truck's gait has no rolls and no yaw regrasps: from its start it reaches only yaws within the
// palm's range; the cube's reaches every held orientation; with regrasps (a gait override), any yaw.
TEST(ObjectControl, NamesAGoalOutOfTheGaitsReach) {
  using Eigen::AngleAxisd;
  using Eigen::Quaterniond;
  auto rz = [](double a) { return Quaterniond(AngleAxisd(a, Eigen::Vector3d::UnitZ())); };
  auto rx = [](double a) { return Quaterniond(AngleAxisd(a, Eigen::Vector3d::UnitX())); };
  auto goal = [](const Quaterniond& q) {
    controller::Goal g;
    g.orientation = q;
    g.label = "g";
    return g;
  };
  auto control = [&](const std::string& object, const std::vector<Quaterniond>& goals, bool regrasp = false) {
    modes::ModelQModesConfig mc = modes::model_q_config_for(object);
    if (regrasp) mc.gait.can_regrasp = true;
    std::vector<controller::Goal> gs;
    for (const auto& q : goals) gs.push_back(goal(q));
    return controller::ObjectControl({}, gs, modes::make_model_q_executor(mc));
  };
  const Quaterniond start = rz(0.2);
  const double limit = modes::model_q_config_for("truck").gait.palm_limit;
  EXPECT_EQ(control("truck", {rz(0.2 + 0.5)}).unreachable_goal(start), "");
  EXPECT_EQ(control("truck", {rz(0.2 - limit + 0.01)}).unreachable_goal(start), "");
  // 90 deg of yaw: the palm's 53 deg, 37 deg short.
  const std::string far = control("truck", {rz(0.2 + M_PI / 2)}).unreachable_goal(start);
  char want[64];
  std::snprintf(want, sizeof want, "%.1f deg from it", (M_PI / 2 - limit) / kDeg);
  EXPECT_NE(far.find("goal 1 (g) is out of reach"), std::string::npos) << far;
  EXPECT_NE(far.find(want), std::string::npos) << far;
  // A roll: as far as it is asked, whatever the yaw.
  const std::string rolled = control("truck", {rz(0.4) * rx(0.5) * start}).unreachable_goal(start);
  EXPECT_NE(rolled.find("28.6 deg from it"), std::string::npos) << rolled;
  // The second goal of a sequence is judged from the start too (the palm's range is absolute).
  EXPECT_NE(control("truck", {rz(0.5), rz(1.6)}).unreachable_goal(start).find("goal 2"), std::string::npos);
  EXPECT_EQ(control("truck", {rz(0.2 + M_PI / 2)}, true).unreachable_goal(start), "");
  EXPECT_EQ(control("cube", {rx(M_PI / 2) * rz(M_PI / 2)}).unreachable_goal(Quaterniond::Identity()), "");
}

TEST(ObjectControl, RejectsABadConfiguration) {
  World w;
  controller::ControlConfig cfg;
  cfg.lambda = 2.0;
  EXPECT_THROW(controller::ObjectControl(cfg, {controller::parse_orientation_goal("B")},
                                         std::make_unique<FakeExecutor>(&w, 1.0, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(controller::ObjectControl({}, {}, std::make_unique<FakeExecutor>(&w, 1.0, 0.0)), std::invalid_argument);
}

}  // namespace
