// The command-line text parsers every process shares: numbers and orientations.
#include "fg/common/cube_faces.hpp"
#include "fg/common/parse.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace fg {
namespace {

TEST(Parse, NumbersAreFiniteAndCounted) {
  EXPECT_EQ(parse_numbers("1,-2.5, 3e-3", 3, "x"), (std::vector<double>{1.0, -2.5, 3e-3}));
  EXPECT_EQ(parse_numbers("0.4", 0, "x").size(), 1u);  // 0: any count
  EXPECT_EQ(parse_numbers("1,2,3,4,5,6", 0, "x").size(), 6u);
  for (const char* bad : {"1,nan,2", "1,inf,2", "1,x,2", "1,2", "1,2,3,4", "", "1;2;3", "1,2,3abc"}) {
    EXPECT_THROW(parse_numbers(bad, 3, "x"), std::invalid_argument) << bad;
  }
  EXPECT_THROW(parse_numbers("", 0, "x"), std::invalid_argument);
  try {
    parse_numbers("1,y,3", 3, "position x,y,z");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "position x,y,z: 'y' is not a number");
  }
}

TEST(Parse, OrientationsAreFacesOrUnitQuaternions) {
  EXPECT_TRUE(parse_orientation("C", "goal").isApprox(cube_face_orientation(2)));
  const Eigen::Quaterniond q = parse_orientation("0.7071068,0,0,0.7071068", "goal");
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  EXPECT_NEAR(q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))), 0.0, 1e-6);
  for (const char* bad : {"G", "0,0,0,2", "0,0,0,0", "1,0,0", "1,0,0,nan"}) {
    EXPECT_THROW(parse_orientation(bad, "start"), std::invalid_argument) << bad;
  }
  try {
    parse_orientation("Z", "start");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "start 'Z': a face must be one of A-F");
  }
}

}  // namespace
}  // namespace fg
