// Protocol 2.0 framing, CRC, stuffing, parser, status decoding, control table and units.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "fg/hw_driver/dxl/control_table.hpp"
#include "fg/hw_driver/dxl/crc.hpp"
#include "fg/hw_driver/dxl/packet.hpp"
#include "fg/hw_driver/dxl/parser.hpp"
#include "fg/hw_driver/dxl/status.hpp"
#include "fg/hw_driver/dxl/units.hpp"
#include "fg/hw_driver/hand_bus.hpp"

namespace fg::hw_driver::dxl {
namespace {

using Bytes = std::vector<std::uint8_t>;
constexpr double kPi = 3.14159265358979323846;

TEST(Crc16, CatalogueCheckValue) {
  // CRC-16/BUYPASS (poly 0x8005, init 0) of "123456789" is 0xFEE8.
  const std::string s = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()), 0xFEE8);
}

TEST(Crc16, ContinuesAcrossChunks) {
  const Bytes b = {1, 2, 3, 4, 5, 6, 7};
  EXPECT_EQ(crc16(b.data() + 3, 4, crc16(b.data(), 3)), crc16(b.data(), b.size()));
}

// Packets from the ROBOTIS Protocol 2.0 e-manual examples.
TEST(Encode, ManualPingExample) {
  EXPECT_EQ(encode(make_ping(1)), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
}

TEST(Encode, ManualReadExample) {
  EXPECT_EQ(encode(make_read(1, 132, 4)),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00, 0x1D, 0x15}));
}

TEST(Encode, ManualWriteExample) {
  EXPECT_EQ(encode(make_write_value(1, 116, 512, 4)),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02, 0x00, 0x00, 0xCA, 0x89}));
}

TEST(Encode, InstructionLayouts) {
  const Packet sr = make_sync_read(132, 4, {1, 2});
  EXPECT_EQ(sr.id, kBroadcastId);
  EXPECT_EQ(sr.instruction, instruction::kSyncRead);
  EXPECT_EQ(sr.params, (Bytes{0x84, 0x00, 0x04, 0x00, 1, 2}));
  const Packet sw = make_sync_write(116, 4, {{1, {0x96, 0, 0, 0}}, {2, {0xAA, 0, 0, 0}}});
  EXPECT_EQ(sw.instruction, instruction::kSyncWrite);
  EXPECT_EQ(sw.params, (Bytes{0x74, 0x00, 0x04, 0x00, 1, 0x96, 0, 0, 0, 2, 0xAA, 0, 0, 0}));
  EXPECT_THROW(make_sync_write(116, 4, {{1, {1, 2}}}), std::invalid_argument);
  EXPECT_EQ(make_reboot(3).instruction, instruction::kReboot);
  EXPECT_TRUE(make_reboot(3).params.empty());
  EXPECT_EQ(encode(make_ping(1)).size(), 10U);
}

TEST(Stuffing, InsertsAfterHeaderPattern) {
  const Bytes body = {0x03, 0xFF, 0xFF, 0xFD, 0x01};
  Bytes out;
  stuff(body.data(), body.size(), out);
  EXPECT_EQ(out, (Bytes{0x03, 0xFF, 0xFF, 0xFD, 0xFD, 0x01}));
  Bytes back;
  ASSERT_TRUE(unstuff(out.data(), out.size(), back));
  EXPECT_EQ(back, body);
}

TEST(Stuffing, RunsOfFfAndTrailingPattern) {
  for (const Bytes& body : {Bytes{0xFF, 0xFF, 0xFF, 0xFD}, Bytes{0xFF, 0xFF, 0xFD, 0xFD}, Bytes{0xFF, 0xFF, 0xFD, 0xFF, 0xFF, 0xFD}}) {
    Bytes s, u;
    stuff(body.data(), body.size(), s);
    EXPECT_GT(s.size(), body.size());
    ASSERT_TRUE(unstuff(s.data(), s.size(), u));
    EXPECT_EQ(u, body);
  }
}

TEST(Stuffing, RejectsUnstuffedPattern) {
  const Bytes bad = {0x55, 0xFF, 0xFF, 0xFD, 0x00};
  Bytes out;
  EXPECT_FALSE(unstuff(bad.data(), bad.size(), out));
  const Bytes tail = {0x55, 0xFF, 0xFF, 0xFD};
  out.clear();
  EXPECT_FALSE(unstuff(tail.data(), tail.size(), out));
}

TEST(Stuffing, LengthFieldCountsStuffedBytes) {
  const Packet p = make_write(1, 116, {0xFF, 0xFF, 0xFD, 0x00});
  const Bytes wire = encode(p);
  EXPECT_EQ(wire.size(), 7U + 1 + 2 + 4 + 1 + 2);  // header, inst, addr, data, stuffing byte, crc
  EXPECT_EQ(wire[5] | (wire[6] << 8), static_cast<int>(wire.size()) - 7);
  PacketParser parser;
  parser.feed(wire.data(), wire.size());
  Packet q;
  ASSERT_TRUE(parser.next(q));
  EXPECT_EQ(q, p);
}

TEST(Parser, ByteByByteWithGarbage) {
  Bytes stream = {0x00, 0x13, 0xFF, 0xFD, 0xFF};
  const Packet a = make_status(3, 0, {1, 2, 3});
  const Packet b = make_status(4, 0x80, {0xFF, 0xFF, 0xFD});
  encode(a, stream);
  stream.insert(stream.end(), {0xFF, 0xFF, 0x42});
  encode(b, stream);
  PacketParser parser;
  std::vector<Packet> got;
  Packet p;
  for (std::uint8_t byte : stream) {
    parser.feed(&byte, 1);
    while (parser.next(p)) got.push_back(p);
  }
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0], a);
  EXPECT_EQ(got[1], b);
  EXPECT_EQ(parser.stats().bytes_discarded, 8U);
  EXPECT_EQ(parser.buffered(), 0U);
}

TEST(Parser, CorruptCrcIsCountedAndNextPacketRecovered) {
  Bytes stream = encode(make_status(1, 0, {9, 9}));
  stream.back() ^= 0x01;
  const Packet good = make_status(2, 0, {7});
  encode(good, stream);
  PacketParser parser;
  parser.feed(stream.data(), stream.size());
  Packet p;
  ASSERT_TRUE(parser.next(p));
  EXPECT_EQ(p, good);
  EXPECT_EQ(parser.stats().crc_errors, 1U);
  EXPECT_FALSE(parser.next(p));
}

TEST(Parser, HostileLengthRejectedWithoutWaiting) {
  PacketParser parser(64);
  Bytes stream = {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0xFF, 0xFF};  // LEN 65535
  const Packet good = make_status(1, 0, {});
  encode(good, stream);
  parser.feed(stream.data(), stream.size());
  Packet p;
  ASSERT_TRUE(parser.next(p));
  EXPECT_EQ(p, good);
  EXPECT_EQ(parser.stats().bad_headers, 1U);
}

TEST(Parser, InvalidIdAndShortLength) {
  PacketParser parser;
  Bytes stream = {0xFF, 0xFF, 0xFD, 0x00, 0xFD, 0x03, 0x00, 0x01, 0, 0,   // ID 0xFD
                  0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x02, 0x00, 0x55, 0};     // LEN 2
  parser.feed(stream.data(), stream.size());
  Packet p;
  EXPECT_FALSE(parser.next(p));
  EXPECT_EQ(parser.stats().bad_headers, 2U);
}

TEST(Parser, TruncatedPacketIsPendingThenReset) {
  const Bytes wire = encode(make_status(4, 0, {1, 2, 3, 4}));
  PacketParser parser;
  parser.feed(wire.data(), wire.size() - 3);
  Packet p;
  EXPECT_FALSE(parser.next(p));
  EXPECT_EQ(parser.pending_id(), 4);
  parser.reset();
  EXPECT_EQ(parser.pending_id(), -1);
  EXPECT_EQ(parser.buffered(), 0U);
}

TEST(Status, DecodesErrorByteAndAlert) {
  StatusReply s;
  ASSERT_TRUE(decode_status(make_status(2, 0x84, {5}), s));
  EXPECT_EQ(s.id, 2);
  EXPECT_TRUE(s.alert);
  EXPECT_EQ(s.error_number, status_error::kDataRange);
  EXPECT_EQ(s.data, (Bytes{5}));
  EXPECT_FALSE(decode_status(make_ping(1), s));
  EXPECT_EQ(status_error_name(3), "CRC error");
  EXPECT_EQ(status_error_name(7), "access error");
  EXPECT_EQ(status_error_name(42), "error 42");
  EXPECT_EQ(describe_hardware_error(0), "none");
  EXPECT_EQ(describe_hardware_error(hw_error::kOverload | hw_error::kOverheating), "overheating+overload");
  EXPECT_EQ(describe_hardware_error(0x02), "bit 1");
}

TEST(ControlTable, AddressesOfTheXm430) {
  namespace x = xm430;
  EXPECT_EQ(x::kOperatingMode.address, 11);
  EXPECT_EQ(x::kCurrentLimit.address, 38);
  EXPECT_EQ(x::kShutdown.address, 63);
  EXPECT_EQ(x::kTorqueEnable.address, 64);
  EXPECT_EQ(x::kHardwareErrorStatus.address, 70);
  EXPECT_EQ(x::kBusWatchdog.address, 98);
  EXPECT_EQ(x::kGoalCurrent.address, 102);
  EXPECT_EQ(x::kProfileVelocity.address, 112);
  EXPECT_EQ(x::kGoalPosition.address, 116);
  EXPECT_EQ(x::kPresentCurrent.address, 126);
  EXPECT_EQ(x::kPresentVelocity.address, 128);
  EXPECT_EQ(x::kPresentPosition.address, 132);
  // The table is ordered, registers do not overlap and fit in the modelled size.
  for (std::size_t i = 1; i < x::kRegisters.size(); ++i) {
    EXPECT_GE(x::kRegisters[i].address, x::kRegisters[i - 1].address + x::kRegisters[i - 1].size) << x::kRegisters[i].name;
  }
  EXPECT_LE(x::kRegisters.back().address + x::kRegisters.back().size, static_cast<int>(x::kTableSize));
  ASSERT_NE(x::find_register_by_name("goal_position"), nullptr);
  EXPECT_EQ(x::find_register(116)->name, "goal_position");
  EXPECT_EQ(x::register_covering(118)->name, "goal_position");
  EXPECT_EQ(x::register_covering(14), nullptr);
  EXPECT_EQ(x::baud_register_value(1000000), 3);
  EXPECT_EQ(x::baud_register_value(12345), -1);
}

TEST(Units, ConversionsAndSaturation) {
  EXPECT_NEAR(ticks_to_rad(4096), 2 * kPi, 1e-12);
  EXPECT_EQ(rad_to_ticks(kPi), 2048);
  EXPECT_EQ(rad_to_ticks(-kPi / 2), -1024);
  EXPECT_EQ(rad_to_ticks(1e30), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(rad_to_ticks(std::nan("")), 0);
  EXPECT_NEAR(velocity_raw_to_rad_s(100), 100 * 0.229 * 2 * kPi / 60, 1e-12);
  EXPECT_NEAR(current_raw_to_amps(1000), 2.69, 1e-12);
  EXPECT_EQ(amps_to_current_raw(2.69), 1000);
  EXPECT_EQ(amps_to_current_raw(1e9), 32767);
  EXPECT_EQ(rad_s_to_profile_velocity_raw(0.0), 0U);
  EXPECT_EQ(rad_s_to_profile_velocity_raw(1e-6), 1U);  // 0 would mean unlimited
  EXPECT_EQ(seconds_to_watchdog_raw(0.1), 5);
  EXPECT_EQ(seconds_to_watchdog_raw(0.001), 1);
  EXPECT_EQ(seconds_to_watchdog_raw(100.0), 127);
  EXPECT_DOUBLE_EQ(wire_time_us(100, 1000000), 1000.0);
}

TEST(WireBytes, FormulasMatchEncodedPackets) {
  using hw_driver::status_bytes;
  EXPECT_EQ(hw_driver::sync_write_bytes(4, 4), encode(make_sync_write(116, 4, {{1, {1, 0, 0, 0}}, {2, {1, 0, 0, 0}}, {3, {1, 0, 0, 0}}, {4, {1, 0, 0, 0}}})).size());
  EXPECT_EQ(hw_driver::sync_read_instruction_bytes(4), encode(make_sync_read(126, 10, {1, 2, 3, 4})).size());
  EXPECT_EQ(status_bytes(10), encode(make_status(1, 0, Bytes(10, 1))).size());
  EXPECT_EQ(hw_driver::read_transaction_bytes(7), encode(make_read(1, 64, 7)).size() + status_bytes(7));
  EXPECT_EQ(hw_driver::write_transaction_bytes(1), encode(make_write_value(1, 64, 1, 1)).size() + status_bytes(0));
}

}  // namespace
}  // namespace fg::hw_driver::dxl
