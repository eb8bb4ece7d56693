// The cube face table: goal "face X" puts face X down with its letter's up along hand +x.
#include <gtest/gtest.h>

#include "fg/common/cube_faces.hpp"

namespace {

TEST(CubeFaces, EachGoalPutsItsFaceDown) {
  for (int i = 0; i < 6; ++i) {
    const Eigen::Quaterniond q = fg::cube_face_orientation(i);
    const auto& f = fg::cube_faces()[static_cast<size_t>(i)];
    EXPECT_TRUE((q * f.normal).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12)) << f.letter;
    EXPECT_TRUE((q * f.up).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12)) << f.letter;
    double angle = 1.0;
    EXPECT_EQ(fg::cube_face_down(q, &angle), i);
    EXPECT_NEAR(angle, 0.0, 1e-6);
    EXPECT_NEAR(f.normal.dot(f.up), 0.0, 1e-12);
  }
}

TEST(CubeFaces, FaceAIsTheIdentityAndLettersParse) {
  EXPECT_NEAR(fg::cube_face_orientation(0).angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
  EXPECT_EQ(fg::cube_face_index('b').value(), 1);
  EXPECT_EQ(fg::cube_face_index('F').value(), 5);
  EXPECT_FALSE(fg::cube_face_index('G').has_value());
  EXPECT_THROW(fg::cube_face_orientation(6), std::out_of_range);
}

TEST(CubeFaces, FaceGoalsAreNinetyOrOneEightyDegreesApart) {
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      const double a = fg::cube_face_orientation(i).angularDistance(fg::cube_face_orientation(j));
      EXPECT_GT(a, 1.5) << i << " " << j;
    }
  }
}


// A start rests on the stand: the cube a face down, the other objects upright, any yaw.
TEST(CubeFaces, RestingTiltOfAStart) {
  constexpr double kDeg = M_PI / 180.0;
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  for (int f = 0; f < 6; ++f) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(AngleAxisd(1.1, Vector3d::UnitZ())) * fg::cube_face_orientation(f);
    EXPECT_NEAR(fg::resting_tilt(q, true), 0.0, 1e-9) << f;
  }
  const Eigen::Quaterniond tilted(AngleAxisd(30 * kDeg, Vector3d(1, 1, 0).normalized()));
  EXPECT_NEAR(fg::resting_tilt(tilted, true), 30 * kDeg, 1e-9);
  EXPECT_NEAR(fg::resting_tilt(tilted, false), 30 * kDeg, 1e-9);
  // On its side: a face down for the cube, 90 deg from upright for the others.
  const Eigen::Quaterniond side(AngleAxisd(90 * kDeg, Vector3d::UnitX()));
  EXPECT_NEAR(fg::resting_tilt(side, true), 0.0, 1e-9);
  EXPECT_NEAR(fg::resting_tilt(side, false), 90 * kDeg, 1e-9);
  EXPECT_NEAR(fg::resting_tilt(Eigen::Quaterniond(AngleAxisd(2.0, Vector3d::UnitZ())), false), 0.0, 1e-9);
  // What the driver and the task check say: nothing within the limit, the tilt beyond it.
  EXPECT_EQ(fg::start_tilt_problem(side, "cube"), "");
  EXPECT_EQ(fg::start_tilt_problem(tilted, "cube"),
            "the cube starts resting on a stand, a face down: tilted 30.0 deg on the stand (at most 15, any yaw)");
  EXPECT_NE(fg::start_tilt_problem(side, "truck").find("upright: tilted 90.0 deg"), std::string::npos);
}

}  // namespace
