// A seeded fuzzer of the Protocol 2.0 receive path: random noise, valid packets with arbitrary content
// and mutated packets (bit flips, dropped/inserted bytes, truncation, hostile LEN, planted headers), fed
// in random chunk sizes to a PacketParser, and every packet it returns handed to a VirtualServo's
// instruction handling and to the status decoder. Used by the tests (fast) and by `dxl_fuzz` (long runs).
#pragma once

#include <cstddef>
#include <cstdint>

#include "fg/hw_driver/dxl/parser.hpp"

namespace fg::hw_driver {

struct FuzzResult {
  std::size_t packets_fed = 0;       // generated packets (noise, valid, mutated)
  std::size_t bytes_fed = 0;
  std::size_t packets_returned = 0;  // packets the parser accepted
  std::size_t violations = 0;        // returned packets that no encoder could have produced (must be 0)
  std::size_t max_buffered = 0;      // most bytes the parser held
  dxl::ParserStats parser;
  double seconds = 0.0;
};

FuzzResult fuzz_receive_path(std::uint64_t seed, std::size_t packets, std::size_t max_length_field = 256);

}  // namespace fg::hw_driver
