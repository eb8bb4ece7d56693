// Decoding of status packets: the error byte (bit 7 = hardware alert, bits 0-6 = error number) and the
// Hardware Error Status register (address 70) bits.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fg/hw_driver/dxl/packet.hpp"

namespace fg::hw_driver::dxl {

namespace status_error {
constexpr std::uint8_t kNone = 0;
constexpr std::uint8_t kResultFail = 1;
constexpr std::uint8_t kInstruction = 2;
constexpr std::uint8_t kCrc = 3;
constexpr std::uint8_t kDataRange = 4;
constexpr std::uint8_t kDataLength = 5;
constexpr std::uint8_t kDataLimit = 6;
constexpr std::uint8_t kAccess = 7;
constexpr std::uint8_t kAlertBit = 0x80;
}  // namespace status_error

// Hardware Error Status bits (same values as fglcm::hand_status_t::HW_ERR_*).
namespace hw_error {
constexpr std::uint8_t kInputVoltage = 0x01;
constexpr std::uint8_t kOverheating = 0x04;
constexpr std::uint8_t kMotorEncoder = 0x08;
constexpr std::uint8_t kElectricalShock = 0x10;
constexpr std::uint8_t kOverload = 0x20;
// Faults after which the servo's Shutdown (63) may have turned its torque off; all need a reboot.
constexpr std::uint8_t kAllKnown = kInputVoltage | kOverheating | kMotorEncoder | kElectricalShock | kOverload;
}  // namespace hw_error

struct StatusReply {
  std::uint8_t id = 0;
  std::uint8_t error_number = 0;  // error byte & 0x7F
  bool alert = false;             // error byte & 0x80: read Hardware Error Status
  std::vector<std::uint8_t> data;
};

// Interprets `p` as a status packet. False if it is not one (wrong instruction or no error byte).
bool decode_status(const Packet& p, StatusReply& out);

// "result fail", "CRC error", ... ; "error N" for numbers outside the table.
std::string status_error_name(std::uint8_t error_number);
// "overload+overheating" etc.; "none" for 0; unknown bits shown as "bit N".
std::string describe_hardware_error(std::uint8_t bits);

}  // namespace fg::hw_driver::dxl
