// The planner process itself (build/bin/planner) as a child process over UDP multicast (ttl=0, a private
// port): it answers valid and invalid requests, survives garbage, reports rejects in its health, and
// exits 0 on SIGTERM.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fglcm/health_t.hpp"
#include "fglcm/plan_request_t.hpp"
#include "fglcm/plan_t.hpp"

extern char** environ;

namespace {

using fglcm::plan_request_t;
using fglcm::plan_t;

plan_request_t request(int64_t id) {
  plan_request_t r{};
  r.request_id = id;
  const double s[4] = {1, 0, 0, 0}, g[4] = {0, 0, 1, 0};  // 180 deg about y
  std::memcpy(r.start_orientation, s, sizeof s);
  std::memcpy(r.goal_orientation, g, sizeof g);
  r.rho = 0.2;
  r.step = 0.02;
  r.variant = plan_request_t::VARIANT_FAST;
  return r;
}

class PlannerProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    url_ = "udpm://239.255.76.67:" + std::to_string(7700 + getpid() % 250) + "?ttl=0";
    bus_ = std::make_unique<fg::Bus>(url_);
    replies_ = std::make_unique<fg::SafeSubscriber<plan_t>>(*bus_, fg::channels::kPlan);
    health_ = std::make_unique<fg::SafeSubscriber<fglcm::health_t>>(*bus_, fg::channels::kHealth);
    std::vector<std::string> args = {PLANNER_EXE, "--lcm-url", url_};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ASSERT_EQ(posix_spawn(&pid_, PLANNER_EXE, nullptr, nullptr, argv.data(), environ), 0);
    // Up when its first health message arrives.
    ASSERT_TRUE(wait_until([&] { return health_->has_message(); }, std::chrono::seconds(5)));
  }
  void TearDown() override {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  template <class Pred>
  bool wait_until(Pred done, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done() && std::chrono::steady_clock::now() < deadline) bus_->wait_for(std::chrono::milliseconds(10));
    return done();
  }
  bool await_reply(int64_t id) {
    return wait_until([&] { return replies_->has_message() && replies_->latest().request_id == id; },
                      std::chrono::seconds(2));
  }

  std::string url_;
  std::unique_ptr<fg::Bus> bus_;
  std::unique_ptr<fg::SafeSubscriber<plan_t>> replies_;
  std::unique_ptr<fg::SafeSubscriber<fglcm::health_t>> health_;
  pid_t pid_ = -1;
};

TEST_F(PlannerProcess, ServesRejectsSurvivesAndStopsCleanly) {
  ASSERT_TRUE(bus_->publish(fg::channels::kPlanRequest, request(1)));
  ASSERT_TRUE(await_reply(1));
  EXPECT_EQ(replies_->latest().status, +plan_t::STATUS_OK);
  EXPECT_LT(replies_->latest().residual, 1e-6);

  plan_request_t bad = request(2);
  bad.goal_orientation[0] = std::nan("");
  ASSERT_TRUE(bus_->publish(fg::channels::kPlanRequest, bad));
  ASSERT_TRUE(await_reply(2));
  EXPECT_EQ(replies_->latest().status, +plan_t::STATUS_BAD_REQUEST);
  EXPECT_EQ(replies_->latest().error_code, +plan_t::ERR_NONFINITE);

  const char junk[] = "\xff\xff\xff\x7f not a plan request";
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(bus_->publish_raw(fg::channels::kPlanRequest, junk, sizeof junk));
  ASSERT_TRUE(bus_->publish(fg::channels::kPlanRequest, request(3)));
  ASSERT_TRUE(await_reply(3));
  EXPECT_EQ(replies_->latest().status, +plan_t::STATUS_OK);

  // Health counts the bad request and the 20 undecodable datagrams and warns.
  ASSERT_TRUE(wait_until(
      [&] {
        return health_->latest().process == fglcm::health_t::PROC_PLANNER && health_->latest().messages_rejected >= 21;
      },
      std::chrono::seconds(3)));
  EXPECT_GE(health_->latest().messages_received, 3);

  int status = 0;
  ASSERT_EQ(kill(pid_, SIGTERM), 0);
  ASSERT_EQ(waitpid(pid_, &status, 0), pid_);
  pid_ = -1;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
