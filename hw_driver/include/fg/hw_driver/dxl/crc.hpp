// CRC-16 of Dynamixel Protocol 2.0 (polynomial 0x8005, initial value 0, no reflection, no final xor;
// the catalogue name is CRC-16/BUYPASS). Hand-written because no packaged Dynamixel SDK exists here and the
// table is 512 bytes of constexpr data; tests check the published check value and e-manual packets.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fg::hw_driver::dxl {

// CRC over `n` bytes, continuing from `crc` (pass 0 to start a new packet).
std::uint16_t crc16(const std::uint8_t* data, std::size_t n, std::uint16_t crc = 0) noexcept;

}  // namespace fg::hw_driver::dxl
