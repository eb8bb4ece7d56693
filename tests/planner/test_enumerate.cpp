#include <cmath>

#include <gtest/gtest.h>

#include "fg/planner/cases.hpp"
#include "fg/planner/fast_planner.hpp"
#include "fg/planner/plan.hpp"

namespace fg::planner {
namespace {

TEST(Enumerate, StepsEverySigmaModeByModeWithTimestamps) {
  const Quat start(Eigen::AngleAxisd(1.0, Eigen::Vector3d(0.2, -1, 0.4).normalized()));
  SO3Plan p;
  p.angles = {0.5, -1.25, 2.0};
  const double step = 0.1;
  PlanTiming timing;
  timing.rot_z_rad_per_s = 0.5;
  timing.rot_x_rad_per_s = 0.25;
  enumerate_plan(start, step, timing, kDefaultMaxWaypoints, &p);
  // ceil(0.5/0.1) + ceil(1.25/0.1) + ceil(2.0/0.1) = 5 + 13 + 20 steps.
  EXPECT_EQ(p.total_steps, 38);
  EXPECT_EQ(p.waypoint_stride, 1);
  ASSERT_EQ(p.waypoints.size(), 39u);
  EXPECT_EQ(p.waypoints.front().mode, Mode::kNone);
  EXPECT_EQ(p.waypoints.front().time_s, 0.0);
  EXPECT_LT(geodesic_distance(p.waypoints.front().orientation, start), 1e-15);
  for (int i = 1; i <= 5; ++i) EXPECT_EQ(p.waypoints[i].mode, Mode::kRotZ);
  for (int i = 6; i <= 18; ++i) EXPECT_EQ(p.waypoints[i].mode, Mode::kRotX);
  for (int i = 19; i <= 38; ++i) EXPECT_EQ(p.waypoints[i].mode, Mode::kRotZ);
  for (std::size_t i = 1; i < p.waypoints.size(); ++i) {
    const double d = geodesic_distance(p.waypoints[i - 1].orientation, p.waypoints[i].orientation);
    EXPECT_LE(d, step + 1e-12);
    EXPECT_GT(d, 0.0);
    EXPECT_GT(p.waypoints[i].time_s, p.waypoints[i - 1].time_s);
  }
  // Mode ends are exact: after psi, after theta, at the end.
  EXPECT_LT(geodesic_distance(p.waypoints[5].orientation, quat_z(0.5) * start), 1e-14);
  EXPECT_LT(geodesic_distance(p.waypoints[18].orientation, quat_x(-1.25) * quat_z(0.5) * start), 1e-14);
  EXPECT_LT(geodesic_distance(p.waypoints.back().orientation, apply_zxz(p.angles, start)), 1e-14);
  EXPECT_NEAR(p.waypoints.back().time_s, 0.5 / 0.5 + 1.25 / 0.25 + 2.0 / 0.5, 1e-12);
}

TEST(Enumerate, ZeroRotationsAreSkippedAndIdentityIsOneWaypoint) {
  SO3Plan p;
  p.angles = {0.0, 0.3, 0.0};
  enumerate_plan(Quat::Identity(), 0.1, {}, kDefaultMaxWaypoints, &p);
  EXPECT_EQ(p.total_steps, 3);
  for (std::size_t i = 1; i < p.waypoints.size(); ++i) EXPECT_EQ(p.waypoints[i].mode, Mode::kRotX);
  SO3Plan id;
  enumerate_plan(Quat::Identity(), 0.1, {}, kDefaultMaxWaypoints, &id);
  EXPECT_EQ(id.total_steps, 0);
  ASSERT_EQ(id.waypoints.size(), 1u);
}

TEST(Enumerate, LongPlansKeepEveryStrideThStepAndTheGoal) {
  const Quat start = Quat::Identity();
  for (std::size_t max_wp : {2u, 3u, 10u, 1024u}) {
    for (double step : {1e-5, 1e-3, 0.01}) {
      SO3Plan p;
      p.angles = {-3.0, 2.5, 1.0};
      enumerate_plan(start, step, {}, max_wp, &p);
      EXPECT_LE(p.waypoints.size(), max_wp);
      EXPECT_GE(p.waypoints.size(), 2u);
      EXPECT_LT(geodesic_distance(p.waypoints.back().orientation, apply_zxz(p.angles, start)), 1e-12);
      for (std::size_t i = 1; i + 1 < p.waypoints.size(); ++i) {
        const double d = geodesic_distance(p.waypoints[i - 1].orientation, p.waypoints[i].orientation);
        EXPECT_LE(d, p.waypoint_stride * step + 1e-9);
      }
    }
  }
}

TEST(Enumerate, RejectsBadArguments) {
  SO3Plan p;
  EXPECT_THROW(enumerate_plan(Quat::Identity(), 0.0, {}, 10, &p), std::invalid_argument);
  EXPECT_THROW(enumerate_plan(Quat::Identity(), 0.1, {}, 1, &p), std::invalid_argument);
  PlanTiming bad;
  bad.rot_x_rad_per_s = 0.0;
  EXPECT_THROW(enumerate_plan(Quat::Identity(), 0.1, bad, 10, &p), std::invalid_argument);
  p.angles = {1.0, 0.0, 0.0};
  EXPECT_THROW(enumerate_plan(Quat::Identity(), 1e-300, {}, 10, &p), std::invalid_argument);
}

TEST(Enumerate, TinyStepsStayBounded) {
  // 3 rad in 1e-9 rad steps: 3e9 steps, more than an int holds; 1024 waypoints kept.
  SO3Plan p;
  p.angles = {-3.0, 0.0, 0.0};
  enumerate_plan(Quat::Identity(), 1e-9, {}, kDefaultMaxWaypoints, &p);
  EXPECT_EQ(p.total_steps, 3000000000LL);
  EXPECT_LE(p.waypoints.size(), kDefaultMaxWaypoints);
  EXPECT_LT(geodesic_distance(p.waypoints.back().orientation, quat_z(-3.0)), 1e-12);
}

}  // namespace
}  // namespace fg::planner
