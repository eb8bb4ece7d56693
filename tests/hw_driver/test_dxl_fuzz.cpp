// Fuzzing the parser and the virtual servo's instruction handling with seeded random and mutated packets.
// The properties: nothing crashes or hangs, memory stays bounded, every packet returned re-encodes to
// bytes with a valid CRC, and valid packets between garbage are all recovered.
#include <gtest/gtest.h>

#include <random>

#include "fg/hw_driver/dxl/crc.hpp"
#include "fg/hw_driver/dxl/packet.hpp"
#include "fg/hw_driver/dxl/parser.hpp"
#include "fg/hw_driver/dxl/status.hpp"
#include "fg/hw_driver/virtual_servo.hpp"

namespace fg::hw_driver::dxl {
namespace {

using Bytes = std::vector<std::uint8_t>;

Packet random_packet(std::mt19937_64& rng) {
  static const std::uint8_t kInstr[] = {instruction::kPing, instruction::kRead, instruction::kWrite,
                                        instruction::kReboot, instruction::kStatus, instruction::kSyncRead,
                                        instruction::kSyncWrite, 0x00, 0xFF, 0xFD};
  Packet p;
  p.id = static_cast<std::uint8_t>(rng() % 4 == 0 ? kBroadcastId : rng() % 253);
  p.instruction = kInstr[rng() % std::size(kInstr)];
  const std::size_t n = rng() % 4 == 0 ? rng() % 200 : rng() % 16;
  for (std::size_t i = 0; i < n; ++i) {
    // Bias toward the bytes that matter to framing.
    const auto r = rng() % 8;
    p.params.push_back(r == 0 ? 0xFF : r == 1 ? 0xFD : r == 2 ? 0x00 : static_cast<std::uint8_t>(rng()));
  }
  return p;
}

void mutate(Bytes& b, std::mt19937_64& rng) {
  if (b.empty()) return;
  switch (rng() % 7) {
    case 0: b[rng() % b.size()] ^= static_cast<std::uint8_t>(1U << (rng() % 8)); break;  // bit flip
    case 1: b.erase(b.begin() + static_cast<std::ptrdiff_t>(rng() % b.size())); break;    // drop a byte
    case 2: b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng() % b.size()), static_cast<std::uint8_t>(rng())); break;
    case 3: b.resize(rng() % b.size()); break;                                              // truncate
    case 4: b[5] = static_cast<std::uint8_t>(rng()); if (b.size() > 6) b[6] = static_cast<std::uint8_t>(rng()); break;  // length
    case 5: b[rng() % b.size()] = 0xFF; break;
    default: {  // a header planted in the middle
      const Bytes h = {0xFF, 0xFF, 0xFD, 0x00};
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng() % b.size()), h.begin(), h.end());
    }
  }
}

void check_returned(const Packet& p) {
  // Whatever the parser returns must be a packet an encoder could have produced.
  const Bytes wire = encode(p);
  ASSERT_GE(wire.size(), 10U);
  const std::uint16_t crc = static_cast<std::uint16_t>(wire[wire.size() - 2] | (wire[wire.size() - 1] << 8));
  ASSERT_EQ(crc16(wire.data(), wire.size() - 2), crc);
  ASSERT_NE(p.id, 0xFD);
  ASSERT_NE(p.id, 0xFF);
}

TEST(Fuzz, HundredThousandRandomAndMutatedPacketsNeverBreakTheParser) {
  std::mt19937_64 rng(20220614);
  PacketParser parser(256);
  VirtualServo servo(1);
  constexpr int kPackets = 100000;
  std::size_t returned = 0, max_buffered = 0;
  Packet out;
  for (int i = 0; i < kPackets; ++i) {
    Bytes b;
    switch (rng() % 3) {
      case 0: {  // pure noise
        b.resize(rng() % 64);
        for (auto& x : b) x = static_cast<std::uint8_t>(rng());
        break;
      }
      case 1: b = encode(random_packet(rng)); break;  // valid framing, arbitrary content
      default: b = encode(random_packet(rng)); mutate(b, rng); break;
    }
    // Feed in random chunk sizes, as serial reads deliver.
    std::size_t off = 0;
    while (off < b.size()) {
      const std::size_t n = std::min<std::size_t>(b.size() - off, 1 + rng() % 32);
      parser.feed(b.data() + off, n);
      off += n;
      while (parser.next(out)) {
        check_returned(out);
        ++returned;
        // The servo firmware model must take any packet too.
        if (out.instruction == instruction::kSyncWrite && out.params.size() > 4) {
          servo.sync_write(static_cast<std::uint16_t>(get_le(&out.params[0], 2)), out.params.data() + 4,
                           out.params.size() - 4, i * 1e-3);
        } else if (out.instruction == instruction::kSyncRead && out.params.size() >= 4) {
          servo.sync_read(static_cast<std::uint16_t>(get_le(&out.params[0], 2)),
                          static_cast<std::uint16_t>(get_le(&out.params[2], 2)), i * 1e-3);
        } else if (out.instruction != instruction::kReboot) {
          servo.handle(out, i * 1e-3);
        }
        StatusReply st;
        decode_status(out, st);
      }
      max_buffered = std::max(max_buffered, parser.buffered());
    }
  }
  EXPECT_GT(returned, static_cast<std::size_t>(kPackets / 4));  // the valid third (and some mutants) got through
  EXPECT_LE(max_buffered, 7U + 256U + 32U);                      // bounded by one maximal frame plus a chunk
  EXPECT_GT(parser.stats().crc_errors, 1000U);
  EXPECT_GT(parser.stats().bytes_discarded, 100000U);
}

TEST(Fuzz, ValidPacketsBetweenGarbageAreAllRecovered) {
  std::mt19937_64 rng(7);
  PacketParser parser(1024);
  std::vector<Packet> sent;
  Bytes stream;
  for (int i = 0; i < 5000; ++i) {
    // Garbage without FF cannot hold a header, so every valid packet must come back, in order.
    const std::size_t g = rng() % 20;
    for (std::size_t k = 0; k < g; ++k) stream.push_back(static_cast<std::uint8_t>(rng() % 0xFF));
    Packet p = random_packet(rng);
    if (p.id == 0xFD) p.id = 1;
    sent.push_back(p);
    encode(p, stream);
  }
  std::vector<Packet> got;
  Packet out;
  for (std::size_t off = 0; off < stream.size();) {
    const std::size_t n = std::min<std::size_t>(stream.size() - off, 1 + rng() % 100);
    parser.feed(stream.data() + off, n);
    off += n;
    while (parser.next(out)) got.push_back(out);
  }
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) ASSERT_EQ(got[i], sent[i]) << "packet " << i;
}

}  // namespace
}  // namespace fg::hw_driver::dxl
