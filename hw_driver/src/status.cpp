#include "fg/hw_driver/dxl/status.hpp"

#include <array>

namespace fg::hw_driver::dxl {

bool decode_status(const Packet& p, StatusReply& out) {
  if (p.instruction != instruction::kStatus || p.params.empty()) return false;
  out.id = p.id;
  out.error_number = p.params[0] & 0x7F;
  out.alert = (p.params[0] & status_error::kAlertBit) != 0;
  out.data.assign(p.params.begin() + 1, p.params.end());
  return true;
}

std::string status_error_name(std::uint8_t error_number) {
  static constexpr std::array<std::string_view, 8> kNames = {
      "no error", "result fail", "instruction error", "CRC error",
      "data range error", "data length error", "data limit error", "access error"};
  if (error_number < kNames.size()) return std::string(kNames[error_number]);
  return "error " + std::to_string(error_number);
}

std::string describe_hardware_error(std::uint8_t bits) {
  if (bits == 0) return "none";
  struct Bit {
    std::uint8_t mask;
    std::string_view name;
  };
  static constexpr std::array<Bit, 5> kBits = {{{hw_error::kInputVoltage, "input voltage"},
                                                {hw_error::kOverheating, "overheating"},
                                                {hw_error::kMotorEncoder, "motor encoder"},
                                                {hw_error::kElectricalShock, "electrical shock"},
                                                {hw_error::kOverload, "overload"}}};
  std::string s;
  for (int b = 0; b < 8; ++b) {
    const std::uint8_t mask = static_cast<std::uint8_t>(1U << b);
    if (!(bits & mask)) continue;
    if (!s.empty()) s += '+';
    bool named = false;
    for (const auto& kb : kBits) {
      if (kb.mask == mask) {
        s += kb.name;
        named = true;
      }
    }
    if (!named) s += "bit " + std::to_string(b);
  }
  return s;
}

}  // namespace fg::hw_driver::dxl
