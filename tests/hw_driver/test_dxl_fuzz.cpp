// Fuzzing the receive path (parser, status decoding, the virtual servo's instruction handling) with
// seeded random and mutated packets. The properties: nothing crashes or hangs, memory stays bounded, every
// packet returned is one an encoder could produce, and valid packets between garbage are all recovered.
#include <gtest/gtest.h>

#include <random>

#include "fg/hw_driver/dxl/packet.hpp"
#include "fg/hw_driver/dxl/parser.hpp"
#include "fg/hw_driver/dxl_fuzz.hpp"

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

TEST(Fuzz, HundredThousandRandomAndMutatedPacketsNeverBreakTheParser) {
  const fg::hw_driver::FuzzResult r = fg::hw_driver::fuzz_receive_path(20220614, 100000, 256);
  EXPECT_EQ(r.packets_fed, 100000U);
  EXPECT_EQ(r.violations, 0U);                         // everything returned is a well-formed packet
  EXPECT_GT(r.packets_returned, 100000U / 4);          // the valid third (and some mutants) got through
  EXPECT_LE(r.max_buffered, 7U + 256U + 32U);          // bounded by one maximal frame plus a chunk
  EXPECT_GT(r.parser.crc_errors, 1000U);               // the mutants were seen and rejected
  EXPECT_GT(r.parser.bad_headers, 1000U);
  EXPECT_GT(r.parser.bytes_discarded, 100000U);
}

TEST(Fuzz, EverySeedIsReproducible) {
  const auto a = fg::hw_driver::fuzz_receive_path(5, 2000);
  const auto b = fg::hw_driver::fuzz_receive_path(5, 2000);
  EXPECT_EQ(a.packets_returned, b.packets_returned);
  EXPECT_EQ(a.parser.crc_errors, b.parser.crc_errors);
  EXPECT_EQ(a.bytes_fed, b.bytes_fed);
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
