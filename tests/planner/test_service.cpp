#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fg/common/validate.hpp"
#include "fg/planner/service.hpp"

namespace fg::planner {
namespace {

using fglcm::plan_request_t;
using fglcm::plan_t;

void set_quat(double out[4], const Quat& q) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

plan_request_t good_request(int8_t variant = plan_request_t::VARIANT_FAST) {
  plan_request_t r{};
  r.utime = 1;
  r.request_id = 77;
  set_quat(r.start_orientation, Quat(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0).normalized())));
  set_quat(r.goal_orientation, Quat(Eigen::AngleAxisd(2.2, Eigen::Vector3d(-1, 0.5, 1).normalized())));
  r.rho = 0.2;
  r.step = kDegToRad;
  r.step_translation = 0.0;
  r.variant = variant;
  return r;
}

Quat wp(const plan_t& p, int i) {
  return Quat(p.waypoint_orientation[i][0], p.waypoint_orientation[i][1], p.waypoint_orientation[i][2],
              p.waypoint_orientation[i][3]);
}

TEST(PlanService, FastRequestGetsAnExactPlan) {
  PlanService dut;
  plan_t reply;
  const plan_request_t req = good_request();
  dut.handle(req, 123, &reply);
  EXPECT_EQ(reply.status, +plan_t::STATUS_OK);
  EXPECT_EQ(reply.error_code, +plan_t::ERR_NONE);
  EXPECT_EQ(reply.request_id, 77);
  EXPECT_EQ(reply.utime, 123);
  std::string why;
  EXPECT_TRUE(fg::validate(reply, &why)) << why;
  const Quat start(req.start_orientation[0], req.start_orientation[1], req.start_orientation[2], req.start_orientation[3]);
  const Quat goal(req.goal_orientation[0], req.goal_orientation[1], req.goal_orientation[2], req.goal_orientation[3]);
  EXPECT_LT(geodesic_distance(apply_zxz({reply.psi, reply.theta, reply.phi}, start), goal), 1e-6);
  EXPECT_LT(reply.residual, 1e-6);
  ASSERT_GE(reply.num_waypoints, 2);
  EXPECT_LT(geodesic_distance(wp(reply, 0), start), 1e-12);
  EXPECT_LT(geodesic_distance(wp(reply, reply.num_waypoints - 1), goal), 1e-6);
  EXPECT_EQ(reply.waypoint_stride, 1);
  // Actions: the non-zero rotations in order, no translation (step_translation = 0).
  ASSERT_GE(reply.num_actions, 1);
  double sum = 0.0;
  for (int i = 0; i < reply.num_actions; ++i) {
    EXPECT_TRUE(reply.action_mode[i] == +plan_t::MODE_ROT_Z || reply.action_mode[i] == +plan_t::MODE_ROT_X);
    sum += std::abs(reply.action_magnitude[i]);
  }
  EXPECT_NEAR(sum, std::abs(reply.psi) + std::abs(reply.theta) + std::abs(reply.phi), 1e-12);
  EXPECT_GT(reply.compute_time_us, 0.0);
  EXPECT_EQ(dut.counts().ok, 1);
}

TEST(PlanService, PaperRequestEndsWithinRho) {
  PlanService dut;
  plan_t reply;
  plan_request_t req = good_request(plan_request_t::VARIANT_PAPER);
  req.step = 2.0 * kDegToRad;
  dut.handle(req, 0, &reply);
  ASSERT_EQ(reply.status, +plan_t::STATUS_OK);
  EXPECT_LT(reply.residual, req.rho);
  const Quat start(req.start_orientation[0], req.start_orientation[1], req.start_orientation[2], req.start_orientation[3]);
  const Quat goal(req.goal_orientation[0], req.goal_orientation[1], req.goal_orientation[2], req.goal_orientation[3]);
  EXPECT_LT(paper_distance(apply_zxz({reply.psi, reply.theta, reply.phi}, start), goal), req.rho);
}

TEST(PlanService, BadRequestsGetErrorRepliesAndAreCounted) {
  PlanService dut;
  plan_t reply;
  struct Bad {
    const char* what;
    void (*mutate)(plan_request_t&);
    int8_t code;
  };
  const Bad bads[] = {
      {"NaN start quaternion", [](plan_request_t& r) { r.start_orientation[2] = std::nan(""); }, plan_t::ERR_NONFINITE},
      {"Inf goal position", [](plan_request_t& r) { r.goal_position[1] = HUGE_VAL; }, plan_t::ERR_NONFINITE},
      {"NaN rho", [](plan_request_t& r) { r.rho = std::nan(""); }, plan_t::ERR_NONFINITE},
      {"non-unit goal", [](plan_request_t& r) { r.goal_orientation[0] *= 1.1; }, plan_t::ERR_QUATERNION},
      {"zero start", [](plan_request_t& r) { for (double& v : r.start_orientation) v = 0.0; }, plan_t::ERR_QUATERNION},
      {"rho = 0", [](plan_request_t& r) { r.rho = 0.0; }, plan_t::ERR_RHO},
      {"rho < 0", [](plan_request_t& r) { r.rho = -0.1; }, plan_t::ERR_RHO},
      {"step = 0", [](plan_request_t& r) { r.step = 0.0; }, plan_t::ERR_STEP},
      {"step > pi/2", [](plan_request_t& r) { r.step = 1.6; }, plan_t::ERR_STEP},
      {"step < 0", [](plan_request_t& r) { r.step = -0.01; }, plan_t::ERR_STEP},
      {"step below the service minimum", [](plan_request_t& r) { r.step = 1e-12; }, plan_t::ERR_STEP},
      {"paper step below its minimum",
       [](plan_request_t& r) { r.variant = plan_request_t::VARIANT_PAPER; r.step = 1e-6; }, plan_t::ERR_STEP},
      {"unknown variant", [](plan_request_t& r) { r.variant = 7; }, plan_t::ERR_VARIANT},
      {"negative variant", [](plan_request_t& r) { r.variant = -1; }, plan_t::ERR_VARIANT},
      {"step_translation < 0", [](plan_request_t& r) { r.step_translation = -0.001; }, plan_t::ERR_STEP_TRANSLATION},
  };
  int64_t n = 0;
  for (const Bad& b : bads) {
    plan_request_t req = good_request();
    req.request_id = 1000 + n;
    b.mutate(req);
    dut.handle(req, 5, &reply);
    ++n;
    EXPECT_EQ(reply.status, +plan_t::STATUS_BAD_REQUEST) << b.what;
    EXPECT_EQ(reply.error_code, b.code) << b.what;
    EXPECT_EQ(reply.request_id, req.request_id) << b.what;
    EXPECT_EQ(reply.num_actions, 0) << b.what;
    EXPECT_EQ(reply.num_waypoints, 0) << b.what;
    EXPECT_EQ(dut.counts().bad_request, n) << b.what;
    EXPECT_FALSE(dut.last_error().empty());
    std::string why;
    EXPECT_TRUE(fg::validate(reply, &why)) << why;
  }
  EXPECT_EQ(dut.counts().by_error[+plan_t::ERR_STEP], 5);
  EXPECT_EQ(dut.counts().ok, 0);
  // And a good request still works afterwards.
  dut.handle(good_request(), 6, &reply);
  EXPECT_EQ(reply.status, +plan_t::STATUS_OK);
}

TEST(PlanService, TranslationStepAndUnreachableTranslation) {
  PlanService dut;
  plan_t reply;
  plan_request_t req = good_request();
  req.step_translation = 0.001;
  req.start_position[1] = 0.0;
  req.goal_position[1] = 0.005;  // y: a mode Model Q has
  dut.handle(req, 0, &reply);
  ASSERT_EQ(reply.status, +plan_t::STATUS_OK);
  ASSERT_GE(reply.num_actions, 2);
  EXPECT_EQ(reply.action_mode[reply.num_actions - 1], +plan_t::MODE_TRANS_Y);
  EXPECT_DOUBLE_EQ(reply.action_magnitude[reply.num_actions - 1], 0.001);

  req.goal_position[0] = 0.01;  // x: Model Q cannot translate along x
  dut.handle(req, 0, &reply);
  EXPECT_EQ(reply.status, +plan_t::STATUS_UNREACHABLE_TRANSLATION);
  for (int i = 0; i < reply.num_actions; ++i) {
    EXPECT_NE(reply.action_mode[i], +plan_t::MODE_TRANS_Y);
    EXPECT_NE(reply.action_mode[i], +plan_t::MODE_TRANS_Z);
  }
  EXPECT_GE(reply.num_waypoints, 2);  // the rotation part stays valid
  EXPECT_EQ(dut.counts().unreachable, 1);
  EXPECT_NE(dut.last_error().find("axis x"), std::string::npos) << dut.last_error();
}

TEST(PlanService, LongPlansAreStridedIntoTheMessage) {
  PlanService dut;
  plan_t reply;
  plan_request_t req = good_request();
  req.step = 1e-4;  // ~30,000 steps
  dut.handle(req, 0, &reply);
  ASSERT_EQ(reply.status, +plan_t::STATUS_OK);
  EXPECT_LE(reply.num_waypoints, +plan_t::MAX_WAYPOINTS);
  EXPECT_GT(reply.waypoint_stride, 1);
  const Quat goal(req.goal_orientation[0], req.goal_orientation[1], req.goal_orientation[2], req.goal_orientation[3]);
  EXPECT_LT(geodesic_distance(wp(reply, reply.num_waypoints - 1), goal), 1e-6);
}

TEST(PlanService, RejectsAConfigurationPlanTCannotExpress) {
  ServiceConfig cfg;
  cfg.translation.available = {true, true, true};
  EXPECT_THROW(PlanService{cfg}, std::invalid_argument);
  ServiceConfig bad;
  bad.timing.rot_z_rad_per_s = -1.0;
  EXPECT_THROW(PlanService{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace fg::planner
