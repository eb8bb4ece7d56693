// Scoring from a synthetic LCM log: tracker error at capture time, goal errors in the state the
// controller judged them reached in, drops, and the plot/CSV writers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include <lcm/lcm-cpp.hpp>

#include "fg/common/channels.hpp"
#include "fg/common/cube_faces.hpp"
#include "fg/common/geometry.hpp"
#include "fg/controller/scoring.hpp"
#include "fglcm/controller_status_t.hpp"
#include "fglcm/object_pose_t.hpp"
#include "fglcm/plan_t.hpp"
#include "fglcm/sim_truth_t.hpp"

namespace {
using namespace fg;
constexpr double kDeg = M_PI / 180.0;

template <class Msg>
void write(lcm::LogFile& log, std::string_view channel, int64_t utime, const Msg& m) {
  std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent e{};
  e.timestamp = utime;
  e.channel = std::string(channel);
  e.datalen = static_cast<int32_t>(buf.size());
  e.data = buf.data();
  log.writeEvent(&e);
}

TEST(Scoring, ScoresASyntheticRun) {
  const std::string dir = ::testing::TempDir() + "/fg_scoring_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/run.lcmlog";
  const Eigen::Quaterniond goal_b = cube_face_orientation(1);
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    // 10 s: the object turns from A to 2 deg short of B over 8 s; the tracker is 1 deg off.
    for (int k = 0; k <= 600; ++k) {
      const int64_t t = k * 16667;
      const double f = std::min(1.0, k / 480.0);
      const Eigen::Quaterniond r = Eigen::Quaterniond::Identity().slerp(f, goal_b);
      const Eigen::Quaterniond shortfall(Eigen::AngleAxisd(2.0 * kDeg * f, Eigen::Vector3d::UnitX()));
      const Eigen::Quaterniond truth_r = shortfall * r;
      fglcm::sim_truth_t tr{};
      tr.utime = t;
      quat_to_wxyz(truth_r, tr.object_orientation);
      vec_to(Eigen::Vector3d(0, 0.001 * f, -0.1), tr.object_position);
      write(log, channels::kSimTruth, t, tr);
      fglcm::object_pose_t p{};
      p.capture_utime = t;
      p.utime = t + 20000;
      quat_to_wxyz(Eigen::Quaterniond(Eigen::AngleAxisd(1.0 * kDeg, Eigen::Vector3d::UnitY())) * truth_r, p.orientation);
      vec_to(Eigen::Vector3d(0.0005, 0.001 * f, -0.1), p.position);
      p.tracking_state = fglcm::object_pose_t::STATE_TRACKING;
      write(log, channels::kObjectPose, t + 20000, p);
      fglcm::controller_status_t st{};
      st.utime = t;
      st.phase = k < 30 ? fglcm::controller_status_t::PHASE_GRASPING
                        : (k < 540 ? fglcm::controller_status_t::PHASE_ORIENT : fglcm::controller_status_t::PHASE_DONE);
      // Two holds on stale inputs, of 6 and 9 ticks.
      if ((k >= 100 && k < 106) || (k >= 200 && k < 209)) st.phase = fglcm::controller_status_t::PHASE_HOLDING;
      st.active_mode = (k / 60) % 2 ? fglcm::plan_t::MODE_ROT_Z : fglcm::plan_t::MODE_ROT_X;
      st.n_actions = k / 30;
      write(log, channels::kControllerStatus, 1700000000000000 + t / 4, st);  // logged at 4x real time
    }
  }
  const auto s = controller::score_log(path, {controller::parse_orientation_goal("B")});
  EXPECT_NEAR(s.tracker_err_deg, 1.0, 0.05);
  EXPECT_NEAR(s.tracker_err_mm, 0.5, 0.05);
  EXPECT_NEAR(s.final_err_deg, 2.0, 0.05);
  ASSERT_EQ(s.goals.size(), 1u);
  EXPECT_TRUE(s.goals[0].reached);
  EXPECT_NEAR(s.goals[0].err_deg, 2.0, 0.05);
  EXPECT_NEAR(s.goals[0].reached_t, 9.0, 0.05);
  EXPECT_NEAR(s.total_time_s, 10.0, 0.01);
  EXPECT_NEAR(s.wall_time_s, 2.5, 0.01);  // from the log's receive times
  EXPECT_NEAR(s.realtime_factor, 4.0, 0.02);
  EXPECT_NEAR(s.final_pos_err_mm, 1.0 - 30.0 / 480.0, 0.05);  // drift since the grasp ended
  EXPECT_FALSE(s.dropped);
  EXPECT_EQ(s.n_actions, 20);
  EXPECT_EQ(s.holds, 2);
  EXPECT_NEAR(s.hold_time_s, 15 * 0.016667, 1e-3);
  EXPECT_TRUE(controller::plot_trajectory(s, dir + "/trajectory.png", "synthetic"));
  EXPECT_TRUE(controller::write_trajectory_csv(s, dir + "/trajectory.csv"));
  EXPECT_GT(std::filesystem::file_size(dir + "/trajectory.png"), 10000u);
  std::filesystem::remove_all(dir);
}

// A goal is judged in the state the controller judged it in: truth at the capture time of its newest
// estimate (published 50 ms after capture here), not at the decision, which a push can follow by a few
// frames (scripts/fig9b.sh seeds 19 and 20: 8-9 deg at the decision, 1.5-1.7 deg in the state seen).
TEST(Scoring, AGoalIsJudgedInTheStateTheControllerSawIt) {
  const std::string dir = ::testing::TempDir() + "/fg_scoring_seen_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/run.lcmlog";
  const Eigen::Quaterniond goal_b = cube_face_orientation(1);
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    // At B from the start; pushed 9 deg off at 5.97 s; the controller says done at 6.0 s.
    for (int k = 0; k <= 420; ++k) {
      const int64_t t = k * 16667;
      const bool pushed = t >= 5970000;
      const Eigen::Quaterniond truth_r =
          Eigen::Quaterniond(Eigen::AngleAxisd(pushed ? 9.0 * kDeg : 0.0, Eigen::Vector3d::UnitX())) * goal_b;
      fglcm::sim_truth_t tr{};
      tr.utime = t;
      quat_to_wxyz(truth_r, tr.object_orientation);
      vec_to(Eigen::Vector3d(0, 0, -0.1), tr.object_position);
      write(log, channels::kSimTruth, t, tr);
      fglcm::object_pose_t p{};
      p.capture_utime = t;
      p.utime = t + 50000;
      quat_to_wxyz(truth_r, p.orientation);
      vec_to(Eigen::Vector3d(0, 0, -0.1), p.position);
      p.tracking_state = fglcm::object_pose_t::STATE_TRACKING;
      write(log, channels::kObjectPose, t + 50000, p);
      fglcm::controller_status_t st{};
      st.utime = t;
      st.phase = t < 6000000 ? fglcm::controller_status_t::PHASE_ORIENT : fglcm::controller_status_t::PHASE_DONE;
      write(log, channels::kControllerStatus, t, st);
    }
  }
  const auto s = controller::score_log(path, {controller::parse_orientation_goal("B")});
  ASSERT_EQ(s.goals.size(), 1u);
  EXPECT_TRUE(s.goals[0].reached);
  EXPECT_NEAR(s.goals[0].reached_t, 6.0, 0.02);
  EXPECT_LT(s.goals[0].err_deg, 0.1);       // in the state the newest estimate showed
  EXPECT_NEAR(s.final_err_deg, 9.0, 0.05);  // the end is judged at the end
  std::filesystem::remove_all(dir);
}

// The end is judged where the task ended, when the controller first reports done or stopped: the
// simulator runs on until the launcher stops it, and a push scheduled past the end still comes. A run
// cut off before its end is judged at its last truth.
TEST(Scoring, TheEndIsJudgedWhereTheTaskEnded) {
  const std::string dir = ::testing::TempDir() + "/fg_scoring_end_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const Eigen::Quaterniond goal_b = cube_face_orientation(1);
  // At B, 1 deg off, from the start; the phase from 6 s on is `end_phase` (or ORIENT throughout); a push
  // at 6.5 s turns it 40 deg and moves it 10 mm.
  auto run = [&](int8_t end_phase, bool ends) {
    const std::string path = dir + "/run" + std::to_string(end_phase) + (ends ? "e" : "") + ".lcmlog";
    {
      lcm::LogFile log(path, "w");
      for (int k = 0; k <= 480; ++k) {
        const int64_t t = k * 16667;
        const bool pushed = t >= 6500000;
        const Eigen::Quaterniond truth_r =
            Eigen::Quaterniond(Eigen::AngleAxisd((pushed ? 41.0 : 1.0) * kDeg, Eigen::Vector3d::UnitX())) * goal_b;
        fglcm::sim_truth_t tr{};
        tr.utime = t;
        quat_to_wxyz(truth_r, tr.object_orientation);
        vec_to(Eigen::Vector3d(0, pushed ? 0.01 : 0.0, -0.1), tr.object_position);
        write(log, channels::kSimTruth, t, tr);
        fglcm::object_pose_t p{};
        p.capture_utime = t;
        p.utime = t + 30000;
        quat_to_wxyz(truth_r, p.orientation);
        vec_to(Eigen::Vector3d(0, pushed ? 0.01 : 0.0, -0.1), p.position);
        p.tracking_state = fglcm::object_pose_t::STATE_TRACKING;
        write(log, channels::kObjectPose, t + 30000, p);
        fglcm::controller_status_t st{};
        st.utime = t;
        st.phase = k < 30 ? fglcm::controller_status_t::PHASE_GRASPING : fglcm::controller_status_t::PHASE_ORIENT;
        if (ends && t >= 6000000) st.phase = end_phase;
        write(log, channels::kControllerStatus, t, st);
      }
    }
    return controller::score_log(path, {controller::parse_orientation_goal("B")});
  };
  const auto done = run(fglcm::controller_status_t::PHASE_DONE, true);
  EXPECT_NEAR(done.final_err_deg, 1.0, 0.05);
  EXPECT_LT(done.final_pos_err_mm, 0.1);
  const auto stopped = run(fglcm::controller_status_t::PHASE_STOPPED, true);
  EXPECT_NEAR(stopped.final_err_deg, 1.0, 0.05);
  const auto cut_off = run(fglcm::controller_status_t::PHASE_ORIENT, false);
  EXPECT_NEAR(cut_off.final_err_deg, 41.0, 0.05);
  EXPECT_NEAR(cut_off.final_pos_err_mm, 10.0, 0.05);
  std::filesystem::remove_all(dir);
}

TEST(Scoring, AMissingLogIsAClearError) {
  EXPECT_THROW(controller::score_log("/nonexistent/run.lcmlog", {controller::parse_orientation_goal("B")}),
               std::runtime_error);
}


// The plot's axis ticks are round numbers with the digits their labels need: a 3.2 s run was labelled
// "0 s 0 s 1 s 1 s 1 s 2 s ..." (tenths of the span, rounded to seconds).
TEST(Scoring, PlotTicksAreRoundNumbers) {
  int dec = -1;
  EXPECT_EQ(controller::nice_ticks(0.0, 3.2, 10, &dec), (std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0}));
  EXPECT_EQ(dec, 1);
  EXPECT_EQ(controller::nice_ticks(-5.2, 28.1, 5, &dec), (std::vector<double>{-5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 25.0}));
  EXPECT_EQ(dec, 0);
  const auto small = controller::nice_ticks(-0.013, 0.012, 5, &dec);
  ASSERT_EQ(small.size(), 5u);
  EXPECT_DOUBLE_EQ(small.front(), -0.01);
  EXPECT_EQ(small[2], 0.0);
  EXPECT_EQ(dec, 3);
  EXPECT_EQ(controller::nice_ticks(0.0, 205.0, 10, &dec).size(), 11u);  // every 20 s
  EXPECT_TRUE(controller::nice_ticks(1.0, 1.0, 5, &dec).empty());
  EXPECT_TRUE(controller::nice_ticks(0.0, std::nan(""), 5, &dec).empty());
}

// Through pitch +-90 deg (a cube turned onto face B and on), the plotted roll/pitch/yaw stay continuous:
// each sample is the triple nearest the last, not the one that jumps 180 deg in roll and yaw.
TEST(Scoring, ThePlottedAnglesAreContinuousThroughPitchNinety) {
  // (Not within 3 deg of 90 itself, where roll and yaw are each ill-defined: only their difference is.)
  std::vector<Eigen::Quaterniond> q;
  for (int i = 0; i <= 180; ++i) {
    if (std::abs(i - 90) < 3) continue;
    const double pitch = i * M_PI / 180.0, wobble = 0.02 * std::sin(0.7 * i);  // a little roll and yaw
    q.emplace_back(Eigen::AngleAxisd(0.3 + wobble, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(-wobble, Eigen::Vector3d::UnitX()));
  }
  const std::vector<Eigen::Vector3d> a = controller::continuous_rpy_deg(q);
  ASSERT_EQ(a.size(), q.size());
  double worst = 0.0;
  for (size_t i = 1; i < a.size(); ++i) worst = std::max(worst, (a[i] - a[i - 1]).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 10.0) << "a jump in the plotted angles";
  EXPECT_NEAR(a.back().y(), 180.0, 1.0);  // pitch carries on past 90 (the other triple)
  // Every triple still names its orientation.
  for (size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d r = a[i] * M_PI / 180.0;
    const Eigen::Quaterniond back = Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX());
    EXPECT_LT(back.angularDistance(q[i]), 1e-6) << i;
  }
}

}  // namespace
