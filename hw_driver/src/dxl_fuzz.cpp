#include "fg/hw_driver/dxl_fuzz.hpp"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <random>

#include "fg/hw_driver/dxl/crc.hpp"
#include "fg/hw_driver/dxl/packet.hpp"
#include "fg/hw_driver/dxl/status.hpp"
#include "fg/hw_driver/virtual_servo.hpp"

namespace fg::hw_driver {
namespace {

using Bytes = std::vector<std::uint8_t>;
using dxl::Packet;

Packet random_packet(std::mt19937_64& rng) {
  namespace in = dxl::instruction;
  static const std::uint8_t kInstr[] = {in::kPing, in::kRead, in::kWrite, in::kReboot, in::kStatus,
                                        in::kSyncRead, in::kSyncWrite, 0x00, 0xFF, 0xFD};
  Packet p;
  p.id = static_cast<std::uint8_t>(rng() % 4 == 0 ? dxl::kBroadcastId : rng() % 253);
  p.instruction = kInstr[rng() % std::size(kInstr)];
  const std::size_t n = rng() % 4 == 0 ? rng() % 200 : rng() % 16;
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = rng() % 8;  // biased toward the bytes that matter to framing
    p.params.push_back(r == 0 ? 0xFF : r == 1 ? 0xFD : r == 2 ? 0x00 : static_cast<std::uint8_t>(rng()));
  }
  return p;
}

void mutate(Bytes& b, std::mt19937_64& rng) {
  if (b.size() < 8) return;
  auto at = [&] { return b.begin() + static_cast<std::ptrdiff_t>(rng() % b.size()); };
  switch (rng() % 7) {
    case 0: b[rng() % b.size()] ^= static_cast<std::uint8_t>(1U << (rng() % 8)); break;
    case 1: b.erase(at()); break;
    case 2: b.insert(at(), static_cast<std::uint8_t>(rng())); break;
    case 3: b.resize(rng() % b.size()); break;
    case 4: b[5] = static_cast<std::uint8_t>(rng()); b[6] = static_cast<std::uint8_t>(rng()); break;  // LEN
    case 5: b[rng() % b.size()] = 0xFF; break;
    default: {
      const Bytes h = {0xFF, 0xFF, 0xFD, 0x00};
      b.insert(at(), h.begin(), h.end());
    }
  }
}

bool encodable(const Packet& p) {
  if (p.id == 0xFD || p.id == 0xFF) return false;
  const Bytes wire = dxl::encode(p);
  const auto crc = static_cast<std::uint16_t>(wire[wire.size() - 2] | (wire[wire.size() - 1] << 8));
  return dxl::crc16(wire.data(), wire.size() - 2) == crc;
}

}  // namespace

FuzzResult fuzz_receive_path(std::uint64_t seed, std::size_t packets, std::size_t max_length_field) {
  const auto t0 = std::chrono::steady_clock::now();
  std::mt19937_64 rng(seed);
  dxl::PacketParser parser(max_length_field);
  VirtualServo servo(1);
  FuzzResult r;
  Packet out;
  dxl::StatusReply st;
  for (std::size_t i = 0; i < packets; ++i) {
    Bytes b;
    switch (rng() % 3) {
      case 0:
        b.resize(rng() % 64);
        for (auto& x : b) x = static_cast<std::uint8_t>(rng());
        break;
      case 1: b = dxl::encode(random_packet(rng)); break;
      default: b = dxl::encode(random_packet(rng)); mutate(b, rng); break;
    }
    ++r.packets_fed;
    r.bytes_fed += b.size();
    for (std::size_t off = 0; off < b.size();) {
      const std::size_t n = std::min<std::size_t>(b.size() - off, 1 + rng() % 32);
      parser.feed(b.data() + off, n);
      off += n;
      while (parser.next(out)) {
        ++r.packets_returned;
        if (!encodable(out)) ++r.violations;
        const double t = static_cast<double>(i) * 1e-3;
        namespace in = dxl::instruction;
        if (out.instruction == in::kSyncWrite && out.params.size() > 4) {
          servo.sync_write(static_cast<std::uint16_t>(dxl::get_le(&out.params[0], 2)), out.params.data() + 4,
                           out.params.size() - 4, t);
        } else if (out.instruction == in::kSyncRead && out.params.size() >= 4) {
          servo.sync_read(static_cast<std::uint16_t>(dxl::get_le(&out.params[0], 2)),
                          static_cast<std::uint16_t>(dxl::get_le(&out.params[2], 2)), t);
        } else if (out.instruction != in::kReboot) {
          servo.handle(out, t);
        }
        dxl::decode_status(out, st);
      }
      r.max_buffered = std::max(r.max_buffered, parser.buffered());
    }
  }
  r.parser = parser.stats();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace fg::hw_driver
