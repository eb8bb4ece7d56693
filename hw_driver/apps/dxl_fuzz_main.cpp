// dxl_fuzz: long seeded fuzzing runs of the Protocol 2.0 receive path (parser, status decoding and the
// virtual servo's instruction handling). Prints packets fed, accepted, rejected by reason, the largest
// buffer held and the throughput. Exit code 0 when no returned packet violates the format, 1 otherwise.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "fg/hw_driver/dxl_fuzz.hpp"

int main(int argc, char** argv) {
  std::uint64_t seed = 1;
  std::size_t packets = 1000000;
  CLI::App app{"Fuzz the Dynamixel Protocol 2.0 receive path with random and mutated packets"};
  app.add_option("--seed", seed, "random seed");
  app.add_option("--packets", packets, "number of random/mutated packets to feed");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  const fg::hw_driver::FuzzResult r = fg::hw_driver::fuzz_receive_path(seed, packets);
  std::printf("dxl fuzz seed %llu: %zu packets (%zu bytes) fed, %zu accepted, %zu format violations; "
              "rejected: %llu CRC errors, %llu bad headers, %llu bad stuffing, %llu bytes skipped; "
              "max buffered %zu bytes; %.0f packets/s\n",
              static_cast<unsigned long long>(seed), r.packets_fed, r.bytes_fed, r.packets_returned, r.violations,
              static_cast<unsigned long long>(r.parser.crc_errors), static_cast<unsigned long long>(r.parser.bad_headers),
              static_cast<unsigned long long>(r.parser.bad_stuffing),
              static_cast<unsigned long long>(r.parser.bytes_discarded), r.max_buffered,
              r.seconds > 0.0 ? static_cast<double>(r.packets_fed) / r.seconds : 0.0);
  return r.violations == 0 ? 0 : 1;
}
