// The planner's transport over an in-process LCM bus (memq://): valid requests get plans, invalid
// requests get error replies, garbage datagrams are counted and never stop the service.
#include <chrono>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/planner/node.hpp"

namespace fg::planner {
namespace {

using fglcm::plan_request_t;
using fglcm::plan_t;

plan_request_t request(int64_t id, int8_t variant = plan_request_t::VARIANT_FAST) {
  plan_request_t r{};
  r.request_id = id;
  const Quat s(Eigen::AngleAxisd(1.0, Eigen::Vector3d(0, 1, 1).normalized()));
  const Quat g(Eigen::AngleAxisd(-2.0, Eigen::Vector3d(1, 0, 0.3).normalized()));
  const double sv[4] = {s.w(), s.x(), s.y(), s.z()}, gv[4] = {g.w(), g.x(), g.y(), g.z()};
  std::memcpy(r.start_orientation, sv, sizeof sv);
  std::memcpy(r.goal_orientation, gv, sizeof gv);
  r.rho = 0.2;
  r.step = 2.0 * kDegToRad;
  r.variant = variant;
  return r;
}

class LcmService : public ::testing::Test {
 protected:
  LcmService() : bus_("memq://"), node_(bus_, service_), replies_(bus_, channels::kPlan) {}

  // Services the bus until `count` replies have arrived in total, or 2 s pass.
  bool await_replies(int64_t count) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (replies_.accepted() < count && std::chrono::steady_clock::now() < deadline)
      bus_.wait_for(std::chrono::milliseconds(5));
    return replies_.accepted() >= count;
  }

  Bus bus_;
  PlanService service_;
  PlannerNode node_;
  SafeSubscriber<plan_t> replies_;
};

TEST_F(LcmService, AnswersValidRequestsOfBothVariants) {
  ASSERT_TRUE(bus_.publish(channels::kPlanRequest, request(1)));
  ASSERT_TRUE(await_replies(1));
  EXPECT_EQ(replies_.latest().request_id, 1);
  EXPECT_EQ(replies_.latest().status, +plan_t::STATUS_OK);
  EXPECT_LT(replies_.latest().residual, 1e-6);

  ASSERT_TRUE(bus_.publish(channels::kPlanRequest, request(2, plan_request_t::VARIANT_PAPER)));
  ASSERT_TRUE(await_replies(2));
  EXPECT_EQ(replies_.latest().request_id, 2);
  EXPECT_EQ(replies_.latest().status, +plan_t::STATUS_OK);
  EXPECT_LT(replies_.latest().residual, 0.2);
  EXPECT_EQ(node_.rejected(), 0);
}

TEST_F(LcmService, AnswersInvalidRequestsWithErrorCodes) {
  plan_request_t bad = request(10);
  bad.rho = -1.0;
  ASSERT_TRUE(bus_.publish(channels::kPlanRequest, bad));
  ASSERT_TRUE(await_replies(1));
  EXPECT_EQ(replies_.latest().request_id, 10);
  EXPECT_EQ(replies_.latest().status, +plan_t::STATUS_BAD_REQUEST);
  EXPECT_EQ(replies_.latest().error_code, +plan_t::ERR_RHO);

  bad = request(11);
  bad.variant = 42;
  ASSERT_TRUE(bus_.publish(channels::kPlanRequest, bad));
  ASSERT_TRUE(await_replies(2));
  EXPECT_EQ(replies_.latest().error_code, +plan_t::ERR_VARIANT);
  EXPECT_EQ(node_.rejected(), 2);
  EXPECT_EQ(service_.counts().bad_request, 2);
}

TEST_F(LcmService, GarbageIsCountedAndTheServiceKeepsWorking) {
  // Truncated request, random bytes, an empty datagram, a valid request with trailing bytes.
  std::vector<uint8_t> enc(static_cast<std::size_t>(request(0).getEncodedSize()));
  request(0).encode(enc.data(), 0, static_cast<int>(enc.size()));
  ASSERT_TRUE(bus_.publish_raw(channels::kPlanRequest, enc.data(), static_cast<unsigned>(enc.size() / 2)));
  std::vector<uint8_t> junk(300);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<uint8_t>(i * 37 + 11);
  ASSERT_TRUE(bus_.publish_raw(channels::kPlanRequest, junk.data(), static_cast<unsigned>(junk.size())));
  ASSERT_TRUE(bus_.publish_raw(channels::kPlanRequest, junk.data(), 0));
  std::vector<uint8_t> longer = enc;
  longer.push_back(0);
  ASSERT_TRUE(bus_.publish_raw(channels::kPlanRequest, longer.data(), static_cast<unsigned>(longer.size())));
  ASSERT_TRUE(bus_.publish(channels::kPlanRequest, request(5)));
  ASSERT_TRUE(await_replies(1));
  EXPECT_EQ(replies_.latest().request_id, 5);
  EXPECT_EQ(replies_.latest().status, +plan_t::STATUS_OK);
  EXPECT_EQ(node_.undecodable(), 4);
  EXPECT_EQ(replies_.accepted(), 1);  // nothing was answered for the garbage
}

}  // namespace
}  // namespace fg::planner
