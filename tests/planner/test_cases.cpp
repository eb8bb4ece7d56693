#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "fg/planner/cases.hpp"

namespace fg::planner {
namespace {

TEST(Cases, ParsesLinesCommentsAndBlanks) {
  std::istringstream in("# start goal\n1 0 0 0  0 0 0 1\n\n  0.7071067811865476 0.7071067811865476 0 0 1 0 0 0\n");
  std::vector<CasePair> cases;
  std::string err;
  ASSERT_TRUE(parse_cases(in, &cases, &err)) << err;
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_DOUBLE_EQ(cases[0].goal.z(), 1.0);
  EXPECT_NEAR(cases[1].start.x(), 0.7071067811865476, 1e-15);
  EXPECT_EQ(cases[1].label, "line 4");
}

TEST(Cases, RejectsBadLinesNamingTheLine) {
  const char* bad[] = {
      "1 0 0 0 1 0 0\n",          // 7 numbers
      "1 0 0 0 1 0 0 0 5\n",      // 9 numbers
      "1 0 0 0 one 0 0 0\n",      // not a number
      "1 0 0 0 nan 0 0 0\n",      // NaN
      "1 0 0 0 2 0 0 0\n",        // not unit
      "1 0 0 0 0 0 0 0\n",        // zero quaternion
  };
  for (const char* text : bad) {
    std::istringstream in(std::string("1 0 0 0 1 0 0 0\n") + text);
    std::vector<CasePair> cases;
    std::string err;
    EXPECT_FALSE(parse_cases(in, &cases, &err)) << text;
    EXPECT_NE(err.find("line 2"), std::string::npos) << err;
  }
}

TEST(Cases, RandomPairsAreSeededAndUnit) {
  const auto a = random_pairs(100, 42), b = random_pairs(100, 42), c = random_pairs(100, 43);
  ASSERT_EQ(a.size(), 100u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].start.coeffs(), b[i].start.coeffs());
    EXPECT_NEAR(a[i].start.norm(), 1.0, 1e-12);
    EXPECT_NEAR(a[i].goal.norm(), 1.0, 1e-12);
  }
  EXPECT_NE(a[0].start.coeffs(), c[0].start.coeffs());
}

TEST(Cases, TwentyFourDistinctCubeOrientations) {
  const auto cube = cube_orientations();
  ASSERT_EQ(cube.size(), 24u);
  for (std::size_t i = 0; i < cube.size(); ++i) {
    const Mat3 m = cube[i].toRotationMatrix();
    EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
    EXPECT_NEAR(m.cwiseAbs().sum(), 3.0, 1e-12);  // maps axes onto axes
    for (std::size_t j = 0; j < i; ++j) EXPECT_GT(geodesic_distance(cube[i], cube[j]), 1.0);
  }
}

TEST(Cases, EdgeCasesCoverTheFamilies) {
  const auto e = edge_case_pairs();
  std::set<std::string> families;
  for (const auto& c : e) families.insert(c.label.substr(0, c.label.find(' ')));
  for (const char* f : {"identity", "theta=0", "theta=pi-e", "theta=e", "flip180", "cube", "pitch", "start"})
    EXPECT_TRUE(families.count(f)) << f;
  EXPECT_GE(e.size(), 24u * 24u);
}

}  // namespace
}  // namespace fg::planner
