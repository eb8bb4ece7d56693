// Pure units of the mode library: pose history statistics, twist and wrap helpers, and the executor's
// handling of bad inputs (no simulator involved).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fg/modes/model_q_executor.hpp"
#include "fg/modes/model_q_modes.hpp"
#include "fg/modes/pose_tracker.hpp"

namespace fg::modes {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PoseEstimate pose_at(int64_t t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  PoseEstimate e;
  e.capture_utime = t;
  e.position = p;
  e.orientation = q;
  e.quality = 0.9;
  e.valid = true;
  return e;
}

MotorStatus motors_ok() {
  MotorStatus m;
  m.utime = 1;
  m.driver_ok = true;
  return m;
}

bool finite(const MotorCommand& c) {
  for (int i = 0; i < kNumMotors; ++i) {
    if (!std::isfinite(c.goal_position[i]) || !std::isfinite(c.current_limit[i]) || !std::isfinite(c.profile_velocity[i])) {
      return false;
    }
  }
  return true;
}

TEST(PoseHistory, MeansVelocityAndOrder) {
  PoseHistory h(10);
  for (int i = 0; i < 20; ++i) {
    PoseSample s;
    s.utime = 1000000 + i * 16667;
    s.com = Eigen::Vector3d(0.0, 0.0, -0.1 - 0.01 * i * 0.016667);  // falling at 10 mm/s
    EXPECT_TRUE(h.add(s));
  }
  EXPECT_EQ(h.size(), 10u);
  PoseSample stale;
  stale.utime = 1000000;
  EXPECT_FALSE(h.add(stale));  // older than the newest: ignored
  EXPECT_NEAR(h.com_velocity(200000).z(), -0.010, 1e-6);
  EXPECT_NEAR(h.linear_speed(100000), 0.010, 1e-4);
  EXPECT_EQ(h.count_since(h.newest_utime() - 2 * 16667), 3u);
  const Eigen::Vector3d m = h.mean_com(2);
  EXPECT_NEAR(m.z(), 0.5 * (h.latest().com.z() + (h.latest().com.z() + 0.01 * 0.016667)), 1e-9);
}

TEST(PoseHistory, OrientationMeanIgnoresQuaternionSign) {
  PoseHistory h;
  PoseSample a, b;
  a.utime = 1;
  a.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  b.utime = 2;
  b.orientation.coeffs() = -Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())).coeffs();
  h.add(a);
  h.add(b);
  EXPECT_NEAR(twist_angle(h.mean_orientation(2), Eigen::Vector3d::UnitZ()), 0.3, 1e-3);
}

TEST(Angles, TiltFromSquare) {
  constexpr double kDeg = M_PI / 180.0;
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  EXPECT_NEAR(tilt_from_square(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
  // Any multiple of 90 deg about any axis sits square; a yaw changes nothing.
  EXPECT_NEAR(tilt_from_square(Eigen::Quaterniond(AngleAxisd(M_PI / 2, Vector3d::UnitX()))), 0.0, 1e-9);
  EXPECT_NEAR(tilt_from_square(Eigen::Quaterniond(AngleAxisd(0.7, Vector3d::UnitZ()))), 0.0, 1e-9);
  const Eigen::Quaterniond pitch(AngleAxisd(10 * kDeg, Vector3d::UnitY()));
  EXPECT_NEAR(tilt_from_square(pitch), 10 * kDeg, 1e-9);
  EXPECT_NEAR(tilt_about_xy(pitch).x(), 0.0, 1e-9);
  EXPECT_NEAR(tilt_about_xy(pitch).y(), 10 * kDeg, 1e-9);
  const Eigen::Quaterniond roll(AngleAxisd(-95 * kDeg, Vector3d::UnitX()));
  EXPECT_NEAR(tilt_from_square(roll), 5 * kDeg, 1e-9);
  EXPECT_NEAR(std::abs(tilt_about_xy(roll).x()), 5 * kDeg, 1e-9);
  EXPECT_NEAR(tilt_about_xy(roll).y(), 0.0, 1e-9);
  // A yawed cube tilted 4 deg about hand y.
  const Eigen::Quaterniond q = Eigen::Quaterniond(AngleAxisd(4 * kDeg, Vector3d::UnitY())) *
                               Eigen::Quaterniond(AngleAxisd(1.1, Vector3d::UnitZ()));
  EXPECT_NEAR(tilt_about_xy(q).y(), 4 * kDeg, 1e-9);
}

// The orientations the modes leave a cube held in: a face normal level (1-2's axle), rolled about it at
// most the landing band from square, any yaw.
TEST(Angles, CubeHoldDistance) {
  constexpr double kDeg = M_PI / 180.0;
  const double band = GaitConfig{}.landing_band;
  using Eigen::AngleAxisd;
  using Eigen::Quaterniond;
  using Eigen::Vector3d;
  auto rz = [](double a) { return Quaterniond(AngleAxisd(a, Vector3d::UnitZ())); };
  auto rx = [](double a) { return Quaterniond(AngleAxisd(a, Vector3d::UnitX())); };
  auto ry = [](double a) { return Quaterniond(AngleAxisd(a, Vector3d::UnitY())); };
  // Every face pair pinched, at any yaw, and rolls within the band.
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      for (const double yaw : {0.0, 0.4, -2.0, 3.1}) {
        for (const double roll : {0.0, 10 * kDeg, -band + 1e-6}) {
          const Quaterniond q = rz(yaw) * rx(roll) * rz(a * M_PI / 2) * rx(b * M_PI / 2);
          EXPECT_NEAR(cube_hold_distance(q, band), 0.0, 1e-6) << a << " " << b << " " << yaw << " " << roll;
        }
      }
    }
  }
  // Rolled 5 deg past the band: 5 deg away, about hand x or (another face pair pinched) hand y.
  EXPECT_NEAR(cube_hold_distance(rz(0.3) * rx(band + 5 * kDeg), band), 5 * kDeg, 1e-6);
  EXPECT_NEAR(cube_hold_distance(ry(band + 5 * kDeg), band), 5 * kDeg, 1e-6);
  // 45 deg about both hand x and y: no face normal is anywhere near level.
  const Quaterniond odd = rx(45 * kDeg) * ry(45 * kDeg);
  Quaterniond near;
  const double d = cube_hold_distance(odd, band, &near);
  EXPECT_GT(d, 20 * kDeg);
  // The nearest is held (distance 0) and about d away.
  EXPECT_NEAR(cube_hold_distance(near, band), 0.0, 1e-6);
  EXPECT_NEAR(near.angularDistance(odd), d, 2 * kDeg);
  // The executor uses it for a cube, with the gait's goal band (default: square orientations only), and
  // holds anything for an object with no faces to square.
  GaitConfig g;
  g.goal_roll_band = band;
  EXPECT_NEAR(ModelQExecutor(object_model_for("cube"), g).hold_distance(odd), d, 1e-12);
  const Quaterniond rolled = rz(0.5) * rx(10 * kDeg);
  EXPECT_NEAR(ModelQExecutor(object_model_for("cube"), g).hold_distance(rolled), 0.0, 1e-9);
  EXPECT_NEAR(ModelQExecutor(object_model_for("cube")).hold_distance(rolled), 10 * kDeg, 1e-9);
  EXPECT_EQ(ModelQExecutor(object_model_for("sphere"), gait_for("sphere")).hold_distance(odd), 0.0);
}

// The orientations a translation leaves a cube in: the 24 square ones. Every product of quarter turns
// is one; a yaw or a roll off square is its own distance from the set (up to 45 deg); the nearest of an
// odd orientation is square and about that far. The executor uses it for the cube only.
TEST(Angles, CubeSquareDistanceIsTheAngleToTheNearestSquareOrientation) {
  constexpr double kDeg = M_PI / 180.0;
  using Eigen::Quaterniond;
  auto rx = [](double a) { return Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())); };
  auto ry = [](double a) { return Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY())); };
  auto rz = [](double a) { return Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); };
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(cube_square_distance(rz(c * M_PI / 2) * ry(b * M_PI / 2) * rx(a * M_PI / 2)), 0.0, 1e-6)
            << a << b << c;
  EXPECT_NEAR(cube_square_distance(rz(30 * kDeg) * rx(M_PI / 2)), 30 * kDeg, 1e-9);
  EXPECT_NEAR(cube_square_distance(rz(-60 * kDeg)), 30 * kDeg, 1e-9);
  EXPECT_NEAR(cube_square_distance(rx(44 * kDeg)), 44 * kDeg, 1e-9);
  const Quaterniond odd = rz(20 * kDeg) * rx(25 * kDeg) * ry(35 * kDeg);
  Quaterniond near;
  const double d = cube_square_distance(odd, &near);
  EXPECT_NEAR(cube_square_distance(near), 0.0, 1e-9);
  EXPECT_NEAR(near.angularDistance(odd), d, 1e-9);
  EXPECT_GT(d, 20 * kDeg);
  EXPECT_NEAR(ModelQExecutor(object_model_for("cube")).translate_hold_distance(odd), d, 1e-12);
  EXPECT_EQ(ModelQExecutor(object_model_for("sphere"), gait_for("sphere")).translate_hold_distance(odd), 0.0);
  EXPECT_FALSE(ModelQExecutor(object_model_for("cube")).translate_hold_limits().empty());
}

TEST(Angles, TwistAndWrap) {
  const Eigen::Quaterniond rz(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond rx(Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(twist_angle(rz, Eigen::Vector3d::UnitZ()), 0.7, 1e-12);
  EXPECT_NEAR(twist_angle(rz, Eigen::Vector3d::UnitX()), 0.0, 1e-12);
  EXPECT_NEAR(twist_angle(rx, Eigen::Vector3d::UnitX()), -1.2, 1e-12);
  EXPECT_NEAR(swing_angle(rx, Eigen::Vector3d::UnitX()), 0.0, 1e-9);
  EXPECT_NEAR(swing_angle(rz, Eigen::Vector3d::UnitX()), 0.7, 1e-9);
  EXPECT_NEAR(swing_angle(rz, Eigen::Vector3d::UnitZ()), 0.0, 1e-9);
  // A roll, then a 3 deg turn about hand y: only the 3 deg is left.
  const Eigen::Quaterniond ry(Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(swing_angle(ry * rx, Eigen::Vector3d::UnitX()), 3 * M_PI / 180, 1e-9);
  EXPECT_NEAR(swing_angle(rx * ry, Eigen::Vector3d::UnitX()), 3 * M_PI / 180, 1e-9);
  EXPECT_NEAR(wrap_pi(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrap_quarter(50 * M_PI / 180), -40 * M_PI / 180, 1e-12);
  EXPECT_NEAR(wrap_quarter(-30 * M_PI / 180), -30 * M_PI / 180, 1e-12);
}

TEST(Executor, RejectsActionsBeforeAGraspAndBadActions) {
  ModelQExecutor ex;
  const MotorStatus m = motors_ok();
  const PoseEstimate p = pose_at(1000, Eigen::Vector3d(0, 0, -0.127));
  ex.begin_action({Mode::kRotZ, 0.1}, 1000, p, m);
  StepResult r = ex.step(17000, p, m);
  EXPECT_EQ(r.status, Status::kFailed);
  EXPECT_NE(r.failure.find("begin_grasp"), std::string::npos) << r.failure;
  EXPECT_TRUE(finite(r.command));

  const Action bad[] = {{Mode::kNone, 0.1}, {static_cast<Mode>(9), 0.1}, {Mode::kRotX, kNaN},
                        {Mode::kRotZ, 100.0}, {Mode::kTransY, 0.5}};
  int64_t t = 20000;
  for (const Action& a : bad) {
    ex.begin_action(a, t, p, m);
    r = ex.step(t += 16667, p, m);
    EXPECT_EQ(r.status, Status::kFailed);
    EXPECT_NE(r.failure.find("invalid action"), std::string::npos) << r.failure;
    EXPECT_TRUE(finite(r.command));
    EXPECT_FALSE(ex.busy());
  }
  EXPECT_EQ(ex.rejects().bad_action, 6);
}

TEST(Executor, CountsBadPosesAndStatusAndFailsSafelyWithoutPoses) {
  ModelQExecutor ex;
  MotorStatus m = motors_ok();
  PoseEstimate p = pose_at(1000, Eigen::Vector3d(0, 0, -0.13));
  ex.begin_grasp(1000, p, m);
  StepResult r = ex.step(17667, p, m);
  EXPECT_EQ(r.status, Status::kRunning);
  // 3-4 start closing on the object: their goals move toward flexion.
  EXPECT_GT(r.command.goal_position[1], 0.5);
  EXPECT_GT(r.command.goal_position[2], 0.5);
  PoseEstimate nan_pose = pose_at(34000, Eigen::Vector3d(kNaN, 0, 0));
  PoseEstimate bad_quat = pose_at(35000, Eigen::Vector3d(0, 0, -0.13));
  bad_quat.orientation.coeffs() << 0.0, 0.0, 0.0, 3.0;
  MotorStatus nan_status = m;
  nan_status.position[0] = kNaN;
  int64_t t = 34333;
  r = ex.step(t, nan_pose, nan_status);
  r = ex.step(t += 16667, bad_quat, m);
  EXPECT_EQ(ex.rejects().bad_pose, 2);
  EXPECT_EQ(ex.rejects().bad_status, 1);
  EXPECT_TRUE(finite(r.command));
  // No valid estimate for longer than the timeout: the grasp fails, the command stays finite (hold).
  PoseEstimate lost = p;
  lost.valid = false;
  while (t < 3000000 && r.status == Status::kRunning) r = ex.step(t += 16667, lost, m);
  EXPECT_EQ(r.status, Status::kFailed);
  EXPECT_NE(r.failure.find("no valid pose"), std::string::npos) << r.failure;
  EXPECT_TRUE(finite(r.command));
  EXPECT_TRUE(finite(ex.hold(m)));
}

TEST(Executor, StopsWhenTheDriverIsNotOk) {
  ModelQExecutor ex;
  MotorStatus m = motors_ok();
  const PoseEstimate p = pose_at(1000, Eigen::Vector3d(0, 0, -0.13));
  ex.begin_grasp(1000, p, m);
  m.driver_ok = false;
  const StepResult r = ex.step(17667, pose_at(17000, p.position), m);
  EXPECT_EQ(r.status, Status::kFailed);
  EXPECT_NE(r.failure.find("driver"), std::string::npos);
}

TEST(Factory, MakesAnExecutorPerObject) {
  ModelQModesConfig c;
  c.object = object_model_for("cube");
  EXPECT_NEAR(c.object.yaw_period, M_PI / 2, 1e-12);
  EXPECT_EQ(object_model_for("sphere").yaw_period, 0.0);
  auto ex = make_model_q_executor(c);
  ASSERT_NE(ex, nullptr);
  EXPECT_EQ(ex->regrasps(), 0);
}

}  // namespace
}  // namespace fg::modes
