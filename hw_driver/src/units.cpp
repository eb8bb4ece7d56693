#include "fg/hw_driver/dxl/units.hpp"

#include <cmath>
#include <limits>

namespace fg::hw_driver::dxl {
namespace {

template <typename Int>
Int saturate_round(double v) noexcept {
  if (std::isnan(v)) return 0;
  const double r = std::round(v);
  if (r <= static_cast<double>(std::numeric_limits<Int>::min())) return std::numeric_limits<Int>::min();
  if (r >= static_cast<double>(std::numeric_limits<Int>::max())) return std::numeric_limits<Int>::max();
  return static_cast<Int>(r);
}

}  // namespace

double ticks_to_rad(std::int32_t ticks) noexcept { return ticks * xm430::kRadPerTick; }
std::int32_t rad_to_ticks(double rad) noexcept { return saturate_round<std::int32_t>(rad / xm430::kRadPerTick); }

double velocity_raw_to_rad_s(std::int32_t raw) noexcept { return raw * xm430::kRadPerSecPerVelocityUnit; }
std::int32_t rad_s_to_velocity_raw(double rad_s) noexcept {
  return saturate_round<std::int32_t>(rad_s / xm430::kRadPerSecPerVelocityUnit);
}

double current_raw_to_amps(std::int16_t raw) noexcept { return raw * xm430::kAmpsPerCurrentUnit; }
std::int16_t amps_to_current_raw(double amps) noexcept {
  return saturate_round<std::int16_t>(amps / xm430::kAmpsPerCurrentUnit);
}

std::uint32_t rad_s_to_profile_velocity_raw(double rad_s) noexcept {
  if (!(rad_s > 0.0)) return 0;
  const double raw = std::ceil(rad_s / xm430::kRadPerSecPerVelocityUnit);
  if (raw >= 32767.0) return 32767;  // Velocity Limit's range on the XM430
  return static_cast<std::uint32_t>(raw < 1.0 ? 1.0 : raw);
}

std::uint8_t seconds_to_watchdog_raw(double seconds) noexcept {
  if (!(seconds > 0.0)) return 0;
  const double units = std::ceil(seconds / xm430::kSecondsPerWatchdogUnit - 1e-9);
  if (units >= 127.0) return 127;
  return static_cast<std::uint8_t>(units < 1.0 ? 1.0 : units);
}

double wire_time_us(std::size_t bytes, int baud) noexcept {
  if (baud <= 0) return std::numeric_limits<double>::infinity();
  return static_cast<double>(bytes) * 10.0 * 1e6 / static_cast<double>(baud);
}

}  // namespace fg::hw_driver::dxl
