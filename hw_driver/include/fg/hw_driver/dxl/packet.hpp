// Dynamixel Protocol 2.0 packets: framing (header, length, byte stuffing, CRC) and instruction builders.
//   FF FF FD 00 | ID | LEN_L LEN_H | INST | params (stuffed) | CRC_L CRC_H
// LEN counts INST + stuffed params + CRC. Inside INST+params every FF FF FD is sent as FF FF FD FD, so the
// header pattern never appears inside a packet body and a receiver can resynchronise on it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace fg::hw_driver::dxl {

namespace instruction {
constexpr std::uint8_t kPing = 0x01;
constexpr std::uint8_t kRead = 0x02;
constexpr std::uint8_t kWrite = 0x03;
constexpr std::uint8_t kRegWrite = 0x04;
constexpr std::uint8_t kAction = 0x05;
constexpr std::uint8_t kFactoryReset = 0x06;
constexpr std::uint8_t kReboot = 0x08;
constexpr std::uint8_t kClear = 0x10;
constexpr std::uint8_t kStatus = 0x55;
constexpr std::uint8_t kSyncRead = 0x82;
constexpr std::uint8_t kSyncWrite = 0x83;
constexpr std::uint8_t kBulkRead = 0x92;
constexpr std::uint8_t kBulkWrite = 0x93;
}  // namespace instruction

constexpr std::uint8_t kBroadcastId = 0xFE;
constexpr std::uint8_t kMaxServoId = 252;      // 253 (0xFD) and 255 (0xFF) are not IDs
constexpr std::size_t kHeaderSize = 7;         // FF FF FD 00 ID LEN_L LEN_H
constexpr std::size_t kMinLengthField = 3;     // INST + CRC
// Largest LEN we ever build or accept; the XM430 control table is 662 bytes, so a full-table read fits.
constexpr std::size_t kMaxLengthField = 1024;

// One decoded packet, with its parameters unstuffed. For a status packet (instruction 0x55) params[0] is
// the error byte and the data follows it.
struct Packet {
  std::uint8_t id = 0;
  std::uint8_t instruction = 0;
  std::vector<std::uint8_t> params;

  bool operator==(const Packet& o) const {
    return id == o.id && instruction == o.instruction && params == o.params;
  }
};

// Appends the wire bytes of `packet` to `out` (stuffing and CRC included). Throws std::length_error when
// the stuffed packet would exceed kMaxLengthField.
void encode(const Packet& packet, std::vector<std::uint8_t>& out);
std::vector<std::uint8_t> encode(const Packet& packet);

// Byte stuffing of an instruction+params body: appends to `out`.
void stuff(const std::uint8_t* body, std::size_t n, std::vector<std::uint8_t>& out);
// Reverses stuff(); returns false (and leaves `out` unspecified) on a body no encoder would produce
// (FF FF FD not followed by FD).
bool unstuff(const std::uint8_t* body, std::size_t n, std::vector<std::uint8_t>& out);

// Little-endian helpers for register values.
void put_le(std::vector<std::uint8_t>& out, std::uint32_t value, std::size_t size);
std::uint32_t get_le(const std::uint8_t* p, std::size_t size) noexcept;
// Sign-extends a `size`-byte little-endian value.
std::int32_t get_le_signed(const std::uint8_t* p, std::size_t size) noexcept;

// Instruction builders. Each returns the packet (not yet encoded).
Packet make_ping(std::uint8_t id);
Packet make_read(std::uint8_t id, std::uint16_t address, std::uint16_t length);
Packet make_write(std::uint8_t id, std::uint16_t address, const std::vector<std::uint8_t>& data);
Packet make_write_value(std::uint8_t id, std::uint16_t address, std::uint32_t value, std::size_t size);
Packet make_reboot(std::uint8_t id);
Packet make_sync_read(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids);
// Every data vector must be `length` bytes; throws std::invalid_argument otherwise.
Packet make_sync_write(std::uint16_t address, std::uint16_t length,
                       const std::vector<std::pair<std::uint8_t, std::vector<std::uint8_t>>>& items);
// Status packet, as a servo sends it (used by the virtual servo bus and by tests).
Packet make_status(std::uint8_t id, std::uint8_t error, const std::vector<std::uint8_t>& data);

}  // namespace fg::hw_driver::dxl
