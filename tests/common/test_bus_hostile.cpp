// Malformed, truncated, wrong-fingerprint and hostile datagrams sent through a real UDP multicast bus
// (ttl=0, loopback only) on every subscribed channel are rejected and counted, and the subscriber keeps
// working: a valid message sent afterwards is accepted.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "fg/common/channels.hpp"
#include "fg/common/safe_subscriber.hpp"

namespace {

// A bus on a port of its own so parallel test runs do not hear each other.
std::string private_udpm_url() {
  const int port = 20000 + static_cast<int>(getpid() % 20000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

std::vector<uint8_t> be32(uint32_t v) {
  return {static_cast<uint8_t>(v >> 24), static_cast<uint8_t>(v >> 16), static_cast<uint8_t>(v >> 8),
          static_cast<uint8_t>(v)};
}

template <class Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

// The hostile datagrams every channel must survive, built for message type Msg.
template <class Msg>
std::vector<std::vector<uint8_t>> hostile_datagrams() {
  std::vector<std::vector<uint8_t>> out;
  const std::vector<uint8_t> valid = encode(Msg{});
  const std::vector<uint8_t> fp(valid.begin(), valid.begin() + 8);
  out.push_back({});                                      // empty
  out.push_back({0x01});                                  // one byte
  out.push_back(std::vector<uint8_t>(valid.begin(), valid.begin() + 8));  // fingerprint only
  out.push_back(std::vector<uint8_t>(valid.begin(), valid.begin() + static_cast<long>(valid.size() / 2)));
  // Length fields of -1, 0 and 0x7fffffff right after the fingerprint (the classic 20-byte crash).
  for (uint32_t len : {0xffffffffu, 0u, 0x7fffffffu}) {
    std::vector<uint8_t> d = fp;
    for (int k = 0; k < 3; ++k) {
      auto b = be32(len);
      d.insert(d.end(), b.begin(), b.end());
    }
    out.push_back(d);
  }
  // Trailing garbage after a valid message.
  {
    std::vector<uint8_t> d = valid;
    d.push_back(0xAB);
    out.push_back(d);
  }
  // Wrong fingerprint: a valid message of another type (or a flipped fingerprint).
  {
    std::vector<uint8_t> d = valid;
    d[0] ^= 0xFF;
    out.push_back(d);
  }
  out.push_back(encode(fglcm::sim_ack_t{}));
  // Random garbage of many sizes.
  std::mt19937 rng(7);
  for (size_t n : {size_t{3}, size_t{20}, size_t{100}, valid.size()}) {
    std::vector<uint8_t> d(n);
    for (auto& b : d) b = static_cast<uint8_t>(rng());
    out.push_back(d);
  }
  return out;
}

// Sends a hostile set on `channel`, then one valid message; checks the counts.
template <class Msg>
void check_channel(fg::Bus& bus, std::string_view channel, const Msg& valid_msg) {
  fg::SafeSubscriber<Msg> sub(bus, channel);
  const auto hostile = hostile_datagrams<Msg>();
  // One datagram at a time, each waited for: a burst of large multi-fragment datagrams can overflow a
  // socket's receive buffer, and a lost datagram would hide whether it was rejected.
  auto seen = [&] { return sub.accepted() + sub.rejected(); };
  auto wait_seen = [&](int64_t n) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (seen() < n && std::chrono::steady_clock::now() < deadline) {
      bus.wait_until(std::chrono::steady_clock::now() + std::chrono::milliseconds(5), true);
    }
  };
  for (size_t i = 0; i < hostile.size(); ++i) {
    bus.publish_raw(channel, hostile[i].data(), static_cast<unsigned>(hostile[i].size()));
    wait_seen(static_cast<int64_t>(i) + 1);
  }
  bus.publish(channel, valid_msg);
  wait_seen(static_cast<int64_t>(hostile.size()) + 1);
  bus.poll();
  const int64_t valid_in_set = std::is_same_v<Msg, fglcm::sim_ack_t> ? 1 : 0;
  EXPECT_EQ(sub.accepted(), 1 + valid_in_set) << channel;
  // Every hostile datagram is rejected (the wrong-type one too, since sim_ack_t is not Msg, except on
  // SIM_ACK itself where it is valid).
  const int64_t expected_rejects = static_cast<int64_t>(hostile.size()) - valid_in_set;
  EXPECT_EQ(sub.rejected(), expected_rejects) << channel << ": " << sub.last_error();
  EXPECT_FALSE(sub.last_error().empty());
}

double kNaN = std::nan("");

class HostileBus : public ::testing::TestWithParam<std::string> {};

TEST_P(HostileBus, EveryChannelRejectsAndCountsAndKeepsWorking) {
  fg::Bus bus(GetParam() == "udpm" ? private_udpm_url() : "memq://");
  namespace ch = fg::channels;

  fglcm::hand_command_t cmd{};
  check_channel(bus, ch::kHandCommand, cmd);
  fglcm::hand_status_t status{};
  check_channel(bus, ch::kHandStatus, status);
  fglcm::object_pose_t pose{};
  pose.orientation[0] = 1.0;
  pose.tracking_state = fglcm::object_pose_t::STATE_TRACKING;
  check_channel(bus, ch::kObjectPose, pose);
  fglcm::sim_truth_t truth{};
  truth.object_orientation[0] = 1.0;
  check_channel(bus, ch::kSimTruth, truth);
  check_channel(bus, ch::kPlanRequest, fglcm::plan_request_t{});
  check_channel(bus, ch::kPlan, fglcm::plan_t{});
  fglcm::task_goal_t goal{};
  goal.orientation[0] = 1.0;
  goal.tolerance_pos = goal.tolerance_rot = 0.01;
  goal.goal_count = 1;
  check_channel(bus, ch::kTaskGoal, goal);
  check_channel(bus, ch::kControllerStatus, fglcm::controller_status_t{});
  fglcm::perturbation_t push{};
  push.duration = 0.1;
  check_channel(bus, ch::kPerturbation, push);
  check_channel(bus, ch::kHealth, fglcm::health_t{});
  fglcm::sim_clock_t clk{};
  clk.next_utime = 1000;
  check_channel(bus, ch::kSimClock, clk);
  check_channel(bus, ch::kSimAck, fglcm::sim_ack_t{});
  check_channel(bus, ch::kCameraPreview, fglcm::camera_preview_t{});
}

TEST_P(HostileBus, WellFormedButInvalidMessagesAreRejected) {
  fg::Bus bus(GetParam() == "udpm" ? private_udpm_url() : "memq://");
  fg::SafeSubscriber<fglcm::hand_command_t> sub(bus, fg::channels::kHandCommand);
  fglcm::hand_command_t bad{};
  bad.goal_position[2] = kNaN;
  bus.publish(fg::channels::kHandCommand, bad);
  bad.goal_position[2] = 0.0;
  bad.current_limit[0] = -1.0;
  bus.publish(fg::channels::kHandCommand, bad);
  bad.current_limit[0] = 1.0;
  bad.goal_position[1] = 1e9;
  bus.publish(fg::channels::kHandCommand, bad);
  fglcm::hand_command_t good{};
  good.seq = 3;
  bus.publish(fg::channels::kHandCommand, good);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (sub.accepted() < 1 && std::chrono::steady_clock::now() < deadline) {
    bus.wait_until(std::chrono::steady_clock::now() + std::chrono::milliseconds(20));
  }
  EXPECT_EQ(sub.counts().rejected_invalid, 3);
  ASSERT_EQ(sub.accepted(), 1);
  EXPECT_EQ(sub.latest().seq, 3);
}

TEST(SafeSubscriber, HandlerExceptionIsContainedAndCounted) {
  fg::Bus bus("memq://");
  fg::SafeSubscriber<fglcm::sim_ack_t> sub(bus, fg::channels::kSimAck);
  int calls = 0;
  sub.set_callback([&](const fglcm::sim_ack_t&) {
    ++calls;
    throw std::runtime_error("boom");
  });
  bus.publish(fg::channels::kSimAck, fglcm::sim_ack_t{});
  bus.publish(fg::channels::kSimAck, fglcm::sim_ack_t{});
  bus.poll();
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(sub.counts().rejected_handler, 2);
  fglcm::sim_ack_t out;
  EXPECT_TRUE(sub.take(&out));
  EXPECT_FALSE(sub.take(&out));
}

TEST(Bus, BadUrlIsAClearError) {
  EXPECT_THROW(fg::Bus("nonsense://x"), fg::BusError);
}

TEST(Bus, UrlResolution) {
  EXPECT_EQ(fg::resolve_lcm_url("memq://"), "memq://");
  setenv("LCM_DEFAULT_URL", "udpm://239.255.76.67:7999?ttl=0", 1);
  EXPECT_EQ(fg::resolve_lcm_url(""), "udpm://239.255.76.67:7999?ttl=0");
  unsetenv("LCM_DEFAULT_URL");
  EXPECT_EQ(fg::resolve_lcm_url(""), fg::kDefaultLcmUrl);
}

INSTANTIATE_TEST_SUITE_P(Transports, HostileBus, ::testing::Values("memq", "udpm"));

}  // namespace
