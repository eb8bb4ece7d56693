#include "fg/hw_driver/dxl/crc.hpp"

#include <array>

namespace fg::hw_driver::dxl {
namespace {

constexpr std::uint16_t kPolynomial = 0x8005;

constexpr std::array<std::uint16_t, 256> make_table() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    std::uint16_t r = static_cast<std::uint16_t>(i << 8);
    for (int bit = 0; bit < 8; ++bit) {
      r = (r & 0x8000U) ? static_cast<std::uint16_t>((r << 1) ^ kPolynomial) : static_cast<std::uint16_t>(r << 1);
    }
    table[i] = r;
  }
  return table;
}

constexpr std::array<std::uint16_t, 256> kTable = make_table();

}  // namespace

std::uint16_t crc16(const std::uint8_t* data, std::size_t n, std::uint16_t crc) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned index = ((crc >> 8) ^ data[i]) & 0xFFU;
    crc = static_cast<std::uint16_t>((crc << 8) ^ kTable[index]);
  }
  return crc;
}

}  // namespace fg::hw_driver::dxl
