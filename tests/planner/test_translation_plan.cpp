#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fg/planner/translation_plan.hpp"

namespace fg::planner {
namespace {

using V = Eigen::Vector3d;

TEST(TranslationPlan, ModelQStepsAlongTheLargestOfYAndZ) {
  const TranslationConfig q;  // Model Q: y, z
  TranslationPlan p = translation_plan(V(0.001, 0.0, 0.0), V(0.0015, -0.004, 0.002), 0.001, q);
  EXPECT_EQ(p.status, TranslationStatus::kStep);
  EXPECT_EQ(p.axis, 1);
  EXPECT_DOUBLE_EQ(p.delta, -0.001);
  EXPECT_TRUE(p.target.isApprox(V(0.001, -0.001, 0.0)));
  p = translation_plan(V(0, 0, 0), V(0, 0.002, -0.003), 0.0005, q);
  EXPECT_EQ(p.axis, 2);
  EXPECT_DOUBLE_EQ(p.delta, -0.0005);
}

TEST(TranslationPlan, AsWrittenTheStepIsTheFullSigmaUnlessClamped) {
  TranslationConfig q;
  TranslationPlan p = translation_plan(V(0, 0, 0), V(0, 0.0002, 0), 0.001, q);
  EXPECT_DOUBLE_EQ(p.delta, 0.001);  // overshoots, as the listing does
  q.clamp_to_goal = true;
  p = translation_plan(V(0, 0, 0), V(0, 0.0002, 0), 0.001, q);
  EXPECT_DOUBLE_EQ(p.delta, 0.0002);
}

TEST(TranslationPlan, MissingAxisIsUnreachableNotSilentlyIgnored) {
  const TranslationConfig q;
  const TranslationPlan p = translation_plan(V(0, 0, 0), V(0.01, 0.02, 0), 0.001, q);
  EXPECT_EQ(p.status, TranslationStatus::kUnreachable);
  EXPECT_EQ(p.missing_axis, 0);
  EXPECT_DOUBLE_EQ(p.missing_m, 0.01);
  EXPECT_EQ(p.axis, -1);
  EXPECT_TRUE(p.target.isApprox(V(0, 0, 0)));
  // Within the tolerance along x it is fine.
  EXPECT_EQ(translation_plan(V(0, 0, 0), V(0.0015, 0.02, 0), 0.001, q).status, TranslationStatus::kStep);
}

TEST(TranslationPlan, AllAxesFollowTheListingIncludingTies) {
  TranslationConfig all;
  all.available = {true, true, true};
  TranslationPlan p = translation_plan(V(0, 0, 0), V(-0.01, 0.004, 0.009), 0.002, all);
  EXPECT_EQ(p.axis, 0);
  EXPECT_DOUBLE_EQ(p.delta, -0.002);
  p = translation_plan(V(0, 0, 0), V(0.003, -0.003, 0.003), 0.001, all);
  EXPECT_EQ(p.axis, 0);  // ties: x first, as in the listing
  p = translation_plan(V(0, 0, 0), V(0.0, -0.003, 0.003), 0.001, all);
  EXPECT_EQ(p.axis, 1);
}

TEST(TranslationPlan, AtGoalAndBadInput) {
  const TranslationConfig q;
  EXPECT_EQ(translation_plan(V(1, 2, 3), V(1, 2, 3), 0.001, q).status, TranslationStatus::kAtGoal);
  EXPECT_EQ(translation_plan(V(0, 0, 0), V(0, 0.01, 0), 0.0, q).status, TranslationStatus::kAtGoal);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(translation_plan(V(nan, 0, 0), V(0, 0, 0), 0.001, q), std::invalid_argument);
  EXPECT_THROW(translation_plan(V(0, 0, 0), V(0, 0, 0), -0.001, q), std::invalid_argument);
  EXPECT_THROW(translation_plan(V(0, 0, 0), V(0, 0, 0), std::numeric_limits<double>::infinity(), q),
               std::invalid_argument);
}

}  // namespace
}  // namespace fg::planner
