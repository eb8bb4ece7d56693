// Validators reject what must never reach process logic.
#include <gtest/gtest.h>

#include <cmath>

#include "fg/common/validate.hpp"

namespace {
const double kNaN = std::nan("");

TEST(Validate, ObjectPose) {
  fglcm::object_pose_t p{};
  p.orientation[0] = 1.0;
  p.tracking_state = fglcm::object_pose_t::STATE_TRACKING;
  p.quality = 0.9;
  std::string why;
  EXPECT_TRUE(fg::validate(p, &why)) << why;
  p.orientation[0] = 0.5;
  EXPECT_FALSE(fg::validate(p, &why));
  p.orientation[0] = 1.0;
  p.position[1] = kNaN;
  EXPECT_FALSE(fg::validate(p, &why));
  p.position[1] = 0.0;
  p.tracking_state = 9;
  EXPECT_FALSE(fg::validate(p, &why));
  p.tracking_state = fglcm::object_pose_t::STATE_TRACKING;
  p.capture_utime = p.utime + 1;
  EXPECT_FALSE(fg::validate(p, &why));
}

TEST(Validate, PlanRequestVerdicts) {
  fglcm::plan_request_t r{};
  r.start_orientation[0] = r.goal_orientation[0] = 1.0;
  r.rho = 0.2;
  r.step = 0.0174;
  std::string why;
  EXPECT_EQ(fg::plan_request_error(r, &why), int8_t{fglcm::plan_t::ERR_NONE});
  r.rho = 0.0;
  EXPECT_EQ(fg::plan_request_error(r, &why), int8_t{fglcm::plan_t::ERR_RHO});
  r.rho = 0.2;
  r.step = 2.0;
  EXPECT_EQ(fg::plan_request_error(r, &why), int8_t{fglcm::plan_t::ERR_STEP});
  r.step = 0.01;
  r.variant = 7;
  EXPECT_EQ(fg::plan_request_error(r, &why), int8_t{fglcm::plan_t::ERR_VARIANT});
  r.variant = 0;
  r.goal_orientation[2] = 0.3;
  EXPECT_EQ(fg::plan_request_error(r, &why), int8_t{fglcm::plan_t::ERR_QUATERNION});
  r.goal_orientation[2] = kNaN;
  EXPECT_EQ(fg::plan_request_error(r, &why), int8_t{fglcm::plan_t::ERR_NONFINITE});
}

TEST(Validate, PerturbationLimits) {
  fglcm::perturbation_t p{};
  p.force[0] = 5.0;
  p.duration = 0.2;
  std::string why;
  EXPECT_TRUE(fg::validate(p, &why)) << why;
  p.force[0] = 50.0;
  EXPECT_FALSE(fg::validate(p, &why));
  p.force[0] = 5.0;
  p.duration = 0.0;
  EXPECT_FALSE(fg::validate(p, &why));
}

TEST(Validate, SimTruthGeomCount) {
  fglcm::sim_truth_t t{};
  t.object_orientation[0] = 1.0;
  std::string why;
  EXPECT_TRUE(fg::validate(t, &why)) << why;
  t.num_geoms = fglcm::sim_truth_t::MAX_GEOMS + 1;
  EXPECT_FALSE(fg::validate(t, &why));
  t.num_geoms = 1;  // geom 0 has a zero quaternion
  EXPECT_FALSE(fg::validate(t, &why));
  t.geom_orientation[0][0] = 1.0;
  EXPECT_TRUE(fg::validate(t, &why)) << why;
}

}  // namespace
