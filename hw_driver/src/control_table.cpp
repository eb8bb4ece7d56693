#include "fg/hw_driver/dxl/control_table.hpp"

namespace fg::hw_driver::dxl::xm430 {

const Register* find_register(std::uint16_t address) noexcept {
  for (const auto& r : kRegisters) {
    if (r.address == address) return &r;
  }
  return nullptr;
}

const Register* find_register_by_name(std::string_view name) noexcept {
  for (const auto& r : kRegisters) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

const Register* register_covering(std::uint16_t address) noexcept {
  for (const auto& r : kRegisters) {
    if (address >= r.address && address < r.address + r.size) return &r;
  }
  return nullptr;
}

int baud_register_value(int bits_per_second) noexcept {
  for (const auto& e : kBaudTable) {
    if (e.bits_per_second == bits_per_second) return e.value;
  }
  return -1;
}

}  // namespace fg::hw_driver::dxl::xm430
