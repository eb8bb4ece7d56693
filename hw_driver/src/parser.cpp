#include "fg/hw_driver/dxl/parser.hpp"

#include <algorithm>

#include "fg/hw_driver/dxl/crc.hpp"

namespace fg::hw_driver::dxl {

PacketParser::PacketParser(std::size_t max_length_field)
    : max_length_field_(std::clamp(max_length_field, kMinLengthField, kMaxLengthField)) {
  buf_.reserve(2 * (kHeaderSize + max_length_field_));
}

void PacketParser::feed(const std::uint8_t* data, std::size_t n) {
  if (n == 0) return;
  // Compact before growing so the buffer stays near one maximal packet plus the new chunk.
  if (start_ > 0 && (start_ >= buf_.size() / 2 || buf_.size() + n > buf_.capacity())) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buf_.insert(buf_.end(), data, data + n);
}

void PacketParser::reset() {
  stats_.bytes_discarded += buffered();
  buf_.clear();
  start_ = 0;
}

void PacketParser::drop(std::size_t n) {
  start_ += n;
  if (start_ >= buf_.size()) {
    buf_.clear();
    start_ = 0;
  }
}

int PacketParser::pending_id() const {
  const std::uint8_t* p = buf_.data() + start_;
  const std::size_t avail = buffered();
  if (avail >= 5 && p[0] == 0xFF && p[1] == 0xFF && p[2] == 0xFD && p[3] == 0x00) return p[4];
  return -1;
}

bool PacketParser::next(Packet& out) {
  for (;;) {
    const std::uint8_t* p = buf_.data() + start_;
    const std::size_t avail = buffered();
    // Find the header FF FF FD 00; keep a possible partial header at the tail.
    std::size_t h = 0;
    while (h + 4 <= avail && !(p[h] == 0xFF && p[h + 1] == 0xFF && p[h + 2] == 0xFD && p[h + 3] == 0x00)) ++h;
    if (h + 4 > avail) {
      // No full header: everything except a tail that could begin one is garbage.
      std::size_t keep = 0;
      if (avail >= 1 && p[avail - 1] == 0xFF) keep = 1;
      if (avail >= 2 && p[avail - 2] == 0xFF && p[avail - 1] == 0xFF) keep = 2;
      if (avail >= 3 && p[avail - 3] == 0xFF && p[avail - 2] == 0xFF && p[avail - 1] == 0xFD) keep = 3;
      stats_.bytes_discarded += avail - keep;
      drop(avail - keep);
      return false;
    }
    if (h > 0) {
      stats_.bytes_discarded += h;
      drop(h);
      continue;
    }
    if (avail < kHeaderSize) return false;
    const std::uint8_t id = p[4];
    const std::size_t len = static_cast<std::size_t>(p[5]) | (static_cast<std::size_t>(p[6]) << 8);
    if (id == 0xFD || id == 0xFF || len < kMinLengthField || len > max_length_field_) {
      ++stats_.bad_headers;
      stats_.bytes_discarded += 1;
      drop(1);
      continue;
    }
    const std::size_t total = kHeaderSize + len;
    if (avail < total) return false;
    const std::uint16_t want = static_cast<std::uint16_t>(p[total - 2] | (p[total - 1] << 8));
    if (crc16(p, total - 2) != want) {
      // Skip one byte only: a genuine packet may start inside this corrupt frame.
      ++stats_.crc_errors;
      stats_.bytes_discarded += 1;
      drop(1);
      continue;
    }
    scratch_.clear();
    if (!unstuff(p + kHeaderSize, len - 2, scratch_) || scratch_.empty()) {
      ++stats_.bad_stuffing;
      stats_.bytes_discarded += total;
      drop(total);
      continue;
    }
    out.id = id;
    out.instruction = scratch_[0];
    out.params.assign(scratch_.begin() + 1, scratch_.end());
    ++stats_.packets;
    drop(total);
    return true;
  }
}

}  // namespace fg::hw_driver::dxl
