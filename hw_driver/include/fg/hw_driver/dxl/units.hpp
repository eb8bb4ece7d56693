// Conversions between XM430 raw register counts and SI units, saturating to the register's range so a
// wild value never wraps around on the wire.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fg/hw_driver/dxl/control_table.hpp"

namespace fg::hw_driver::dxl {

double ticks_to_rad(std::int32_t ticks) noexcept;
std::int32_t rad_to_ticks(double rad) noexcept;  // rounds; saturates to int32

double velocity_raw_to_rad_s(std::int32_t raw) noexcept;
std::int32_t rad_s_to_velocity_raw(double rad_s) noexcept;

double current_raw_to_amps(std::int16_t raw) noexcept;
std::int16_t amps_to_current_raw(double amps) noexcept;  // saturates to int16

// Profile Velocity (112): 0 means "no limit" on the servo, so a positive speed maps to at least 1 count.
std::uint32_t rad_s_to_profile_velocity_raw(double rad_s) noexcept;

// Bus Watchdog (98) count for a timeout: 1..127 units of 20 ms (rounded up, saturated).
std::uint8_t seconds_to_watchdog_raw(double seconds) noexcept;

// Time on the wire of `bytes` bytes at `baud` with 8N1 framing (10 bits per byte), microseconds.
double wire_time_us(std::size_t bytes, int baud) noexcept;

}  // namespace fg::hw_driver::dxl
