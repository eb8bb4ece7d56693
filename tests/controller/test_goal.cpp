#include <gtest/gtest.h>

#include "fg/common/cube_faces.hpp"
#include "fg/controller/goal.hpp"

namespace {
using fg::controller::parse_face_sequence;
using fg::controller::parse_orientation_goal;

TEST(Goal, FacesAndQuaternions) {
  const auto b = parse_orientation_goal("b");
  EXPECT_EQ(b.face, 1);
  EXPECT_NEAR(b.orientation.angularDistance(fg::cube_face_orientation(1)), 0.0, 1e-12);
  const auto q = parse_orientation_goal("0.7071068,0,0.7071068,0");
  EXPECT_EQ(q.face, -1);
  EXPECT_NEAR(q.orientation.norm(), 1.0, 1e-12);
  const auto seq = parse_face_sequence("F,A,B,C,D,E,F");
  ASSERT_EQ(seq.size(), 7u);
  EXPECT_EQ(seq.front().label, "F");
}

TEST(Goal, BadInputIsAClearError) {
  EXPECT_THROW(parse_orientation_goal("G"), std::invalid_argument);
  EXPECT_THROW(parse_orientation_goal("1,0,0"), std::invalid_argument);
  EXPECT_THROW(parse_orientation_goal("2,0,0,0"), std::invalid_argument);
  EXPECT_THROW(parse_orientation_goal("nan,0,0,0"), std::invalid_argument);
  EXPECT_THROW(parse_orientation_goal("1,x,0,0"), std::invalid_argument);
  EXPECT_THROW(parse_face_sequence("A,,B"), std::invalid_argument);
  EXPECT_THROW(parse_face_sequence("A,BB"), std::invalid_argument);
  EXPECT_THROW(fg::controller::parse_position("0,0,9"), std::invalid_argument);
  // Translations: y and z only, at most 30 mm.
  EXPECT_EQ(fg::controller::parse_translation("0,-0.018,0.002"), Eigen::Vector3d(0.0, -0.018, 0.002));
  EXPECT_THROW(fg::controller::parse_translation("0.001,0,0"), std::invalid_argument);
  EXPECT_THROW(fg::controller::parse_translation("0,0.031,0"), std::invalid_argument);
  EXPECT_THROW(fg::controller::parse_translation("0,nan,0"), std::invalid_argument);
  EXPECT_THROW(fg::controller::parse_translation("0,-0.018"), std::invalid_argument);
  // The message names what was parsed: a bad start is not called a goal.
  auto message = [](const std::string& text, const char* what) {
    try {
      parse_orientation_goal(text, what);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("Z", "start"), "start 'Z': a face must be one of A-F");
  EXPECT_EQ(message("Z", "goal"), "goal 'Z': a face must be one of A-F");
  EXPECT_EQ(message("2,0,0,0", "start").rfind("start orientation '2,0,0,0' is not a unit quaternion", 0), 0u);
  EXPECT_EQ(message("1,0,0", "start").rfind("start orientation w,x,y,z: expected 4", 0), 0u);
}

}  // namespace
