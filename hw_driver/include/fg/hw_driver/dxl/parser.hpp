// Streaming parser of Dynamixel Protocol 2.0 packets from an untrusted byte stream.
// Bytes arrive in arbitrary chunks (serial reads); garbage, truncated, corrupted or hostile packets are
// skipped and counted, and the parser resynchronises on the next header. Memory is bounded: a LEN field
// above the configured maximum is rejected at once instead of being waited for.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fg/hw_driver/dxl/packet.hpp"

namespace fg::hw_driver::dxl {

struct ParserStats {
  std::uint64_t packets = 0;         // packets returned
  std::uint64_t bytes_discarded = 0;  // bytes skipped while looking for a header
  std::uint64_t crc_errors = 0;       // complete frames whose CRC did not match
  std::uint64_t bad_headers = 0;      // header with an invalid ID or an out-of-range LEN
  std::uint64_t bad_stuffing = 0;     // CRC-valid frame whose body no encoder would produce
};

class PacketParser {
 public:
  // `max_length_field` bounds the LEN accepted (and so the memory held); clamped to [3, kMaxLengthField].
  explicit PacketParser(std::size_t max_length_field = kMaxLengthField);

  void feed(const std::uint8_t* data, std::size_t n);
  // Extracts the next complete, CRC-valid packet; false when more bytes are needed.
  bool next(Packet& out);
  // Drops everything buffered (e.g. after a timeout). Buffered bytes count as discarded.
  void reset();

  std::size_t buffered() const { return buf_.size() - start_; }
  // ID of a packet whose header has arrived but not its end (a truncated reply at a timeout); -1 if none.
  int pending_id() const;
  const ParserStats& stats() const { return stats_; }

 private:
  void drop(std::size_t n);

  std::size_t max_length_field_;
  std::vector<std::uint8_t> buf_;
  std::size_t start_ = 0;  // first unconsumed byte in buf_
  std::vector<std::uint8_t> scratch_;
  ParserStats stats_;
};

}  // namespace fg::hw_driver::dxl
