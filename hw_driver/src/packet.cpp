#include "fg/hw_driver/dxl/packet.hpp"

#include <stdexcept>
#include <string>

#include "fg/hw_driver/dxl/crc.hpp"

namespace fg::hw_driver::dxl {

void stuff(const std::uint8_t* body, std::size_t n, std::vector<std::uint8_t>& out) {
  // Track how much of FF FF FD the emitted tail matches; a full match gets an extra FD.
  int matched = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t b = body[i];
    out.push_back(b);
    if (b == 0xFF) {
      matched = (matched >= 1) ? 2 : 1;
    } else if (b == 0xFD && matched == 2) {
      out.push_back(0xFD);
      matched = 0;
    } else {
      matched = 0;
    }
  }
}

bool unstuff(const std::uint8_t* body, std::size_t n, std::vector<std::uint8_t>& out) {
  int matched = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t b = body[i];
    out.push_back(b);
    if (b == 0xFF) {
      matched = (matched >= 1) ? 2 : 1;
    } else if (b == 0xFD && matched == 2) {
      if (i + 1 >= n || body[i + 1] != 0xFD) return false;
      ++i;  // drop the stuffing byte
      matched = 0;
    } else {
      matched = 0;
    }
  }
  return true;
}

void encode(const Packet& packet, std::vector<std::uint8_t>& out) {
  const std::size_t start = out.size();
  out.insert(out.end(), {0xFF, 0xFF, 0xFD, 0x00, packet.id, 0x00, 0x00});
  // Instruction and params are stuffed as one body so a pattern straddling them is caught.
  std::vector<std::uint8_t> body;
  body.reserve(packet.params.size() + 1);
  body.push_back(packet.instruction);
  body.insert(body.end(), packet.params.begin(), packet.params.end());
  stuff(body.data(), body.size(), out);
  const std::size_t length_field = out.size() - start - kHeaderSize + 2;
  if (length_field > kMaxLengthField) {
    out.resize(start);
    throw std::length_error("dxl packet too long: LEN " + std::to_string(length_field));
  }
  out[start + 5] = static_cast<std::uint8_t>(length_field & 0xFF);
  out[start + 6] = static_cast<std::uint8_t>(length_field >> 8);
  const std::uint16_t crc = crc16(out.data() + start, out.size() - start);
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
}

std::vector<std::uint8_t> encode(const Packet& packet) {
  std::vector<std::uint8_t> out;
  encode(packet, out);
  return out;
}

void put_le(std::vector<std::uint8_t>& out, std::uint32_t value, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) out.push_back(static_cast<std::uint8_t>((value >> (8 * i)) & 0xFF));
}

std::uint32_t get_le(const std::uint8_t* p, std::size_t size) noexcept {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < size && i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

std::int32_t get_le_signed(const std::uint8_t* p, std::size_t size) noexcept {
  const std::uint32_t v = get_le(p, size);
  if (size >= 4) return static_cast<std::int32_t>(v);
  const std::uint32_t sign = 1U << (8 * size - 1);
  const std::uint32_t mask = (1U << (8 * size)) - 1U;
  const std::uint32_t u = v & mask;
  return (u & sign) ? static_cast<std::int32_t>(u) - static_cast<std::int32_t>(mask + 1U) : static_cast<std::int32_t>(u);
}

Packet make_ping(std::uint8_t id) { return Packet{id, instruction::kPing, {}}; }

namespace {
// Params built by index into a presized vector: GCC 12 mis-warns (-Warray-bounds) on insert after push_back.
void set_le(std::vector<std::uint8_t>& v, std::size_t at, std::uint32_t value, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) v[at + i] = static_cast<std::uint8_t>((value >> (8 * i)) & 0xFF);
}
}  // namespace

Packet make_read(std::uint8_t id, std::uint16_t address, std::uint16_t length) {
  Packet p{id, instruction::kRead, std::vector<std::uint8_t>(4)};
  set_le(p.params, 0, address, 2);
  set_le(p.params, 2, length, 2);
  return p;
}

Packet make_write(std::uint8_t id, std::uint16_t address, const std::vector<std::uint8_t>& data) {
  Packet p{id, instruction::kWrite, std::vector<std::uint8_t>(2 + data.size())};
  set_le(p.params, 0, address, 2);
  for (std::size_t i = 0; i < data.size(); ++i) p.params[2 + i] = data[i];
  return p;
}

Packet make_write_value(std::uint8_t id, std::uint16_t address, std::uint32_t value, std::size_t size) {
  std::vector<std::uint8_t> data(size);
  set_le(data, 0, value, size);
  return make_write(id, address, data);
}

Packet make_reboot(std::uint8_t id) { return Packet{id, instruction::kReboot, {}}; }

Packet make_sync_read(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids) {
  Packet p{kBroadcastId, instruction::kSyncRead, std::vector<std::uint8_t>(4 + ids.size())};
  set_le(p.params, 0, address, 2);
  set_le(p.params, 2, length, 2);
  for (std::size_t i = 0; i < ids.size(); ++i) p.params[4 + i] = ids[i];
  return p;
}

Packet make_sync_write(std::uint16_t address, std::uint16_t length,
                       const std::vector<std::pair<std::uint8_t, std::vector<std::uint8_t>>>& items) {
  Packet p{kBroadcastId, instruction::kSyncWrite, std::vector<std::uint8_t>(4 + items.size() * (1 + length))};
  set_le(p.params, 0, address, 2);
  set_le(p.params, 2, length, 2);
  std::size_t at = 4;
  for (const auto& [id, data] : items) {
    if (data.size() != length) {
      throw std::invalid_argument("sync write: servo " + std::to_string(id) + " has " + std::to_string(data.size()) +
                                  " bytes, expected " + std::to_string(length));
    }
    p.params[at++] = id;
    for (std::uint8_t b : data) p.params[at++] = b;
  }
  return p;
}

Packet make_status(std::uint8_t id, std::uint8_t error, const std::vector<std::uint8_t>& data) {
  Packet p{id, instruction::kStatus, std::vector<std::uint8_t>(1 + data.size())};
  p.params[0] = error;
  for (std::size_t i = 0; i < data.size(); ++i) p.params[1 + i] = data[i];
  return p;
}

}  // namespace fg::hw_driver::dxl
