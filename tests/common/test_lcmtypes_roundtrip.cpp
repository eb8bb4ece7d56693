// Every message type survives encode -> decode -> encode bit for bit, and decodes to its full size.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "fg/common/validate.hpp"

namespace {

template <class Msg>
class RoundTrip : public ::testing::Test {};

using AllTypes = ::testing::Types<fglcm::camera_preview_t, fglcm::controller_status_t, fglcm::hand_command_t,
                                  fglcm::hand_status_t, fglcm::health_t, fglcm::object_pose_t, fglcm::perturbation_t,
                                  fglcm::plan_request_t, fglcm::plan_t, fglcm::sim_ack_t, fglcm::sim_clock_t,
                                  fglcm::sim_truth_t, fglcm::task_goal_t>;
TYPED_TEST_SUITE(RoundTrip, AllTypes);

template <class Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> buf(static_cast<size_t>(m.getEncodedSize()));
  const int n = m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  EXPECT_EQ(n, static_cast<int>(buf.size()));
  return buf;
}

TYPED_TEST(RoundTrip, RandomPayloadsRoundTripBitForBit) {
  using Msg = TypeParam;
  std::mt19937 rng(12345);
  const Msg zero{};
  const std::vector<uint8_t> zero_bytes = encode(zero);
  for (int trial = 0; trial < 20; ++trial) {
    // Random payload bytes behind the correct fingerprint: decoding them gives a message with random
    // field values (booleans normalised), which must then survive a round trip exactly.
    std::vector<uint8_t> raw = zero_bytes;
    for (size_t i = 8; i < raw.size(); ++i) raw[i] = static_cast<uint8_t>(rng());
    Msg first;
    ASSERT_EQ(first.decode(raw.data(), 0, static_cast<int>(raw.size())), static_cast<int>(raw.size()));
    const std::vector<uint8_t> bytes = encode(first);
    ASSERT_EQ(bytes.size(), raw.size());
    EXPECT_NE(bytes, zero_bytes);
    Msg second;
    ASSERT_EQ(second.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
    EXPECT_EQ(encode(second), bytes);
  }
}

TYPED_TEST(RoundTrip, TruncatedPayloadIsRefusedByTheDecoder) {
  using Msg = TypeParam;
  const std::vector<uint8_t> bytes = encode(Msg{});
  Msg m;
  for (size_t cut : {size_t{0}, size_t{4}, size_t{8}, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_LT(m.decode(bytes.data(), 0, static_cast<int>(cut)), 0) << "cut at " << cut;
  }
}

TEST(RoundTripFields, HandCommandFieldsSurvive) {
  fglcm::hand_command_t c{};
  c.utime = 1234567;
  c.seq = 42;
  for (int i = 0; i < 4; ++i) {
    c.goal_position[i] = 0.1 * i - 0.05;
    c.torque_enable[i] = (i % 2) == 0;
    c.current_limit[i] = 0.5 + i;
    c.profile_velocity[i] = 3.0;
  }
  const auto bytes = encode(c);
  fglcm::hand_command_t d{};
  ASSERT_EQ(d.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  EXPECT_EQ(d.utime, c.utime);
  EXPECT_EQ(d.seq, c.seq);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(d.goal_position[i], c.goal_position[i]);
    EXPECT_EQ(d.torque_enable[i], c.torque_enable[i]);
    EXPECT_DOUBLE_EQ(d.current_limit[i], c.current_limit[i]);
  }
}

}  // namespace
