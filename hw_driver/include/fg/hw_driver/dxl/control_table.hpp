// The XM430-W350 control table (Protocol 2.0 firmware), as data: one row per register with its address,
// size, access, memory area, signedness, factory value and SI unit. Both the driver (addresses, sizes,
// conversions) and the virtual servo (initial table, write permissions) read this one table.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fg::hw_driver::dxl {

enum class Access : std::uint8_t { kRead, kReadWrite };
enum class Area : std::uint8_t { kEeprom, kRam };  // EEPROM registers are writable only with torque off

struct Register {
  std::string_view name;
  std::uint16_t address;
  std::uint8_t size;  // bytes
  Access access;
  Area area;
  bool is_signed;
  std::int32_t initial;  // factory value
  double unit_si;        // one raw count in SI units (rad, rad/s, A, s, V, degC); 0 = no physical unit
};

namespace xm430 {

constexpr std::uint16_t kModelNumberW350 = 1020;
constexpr double kTwoPi = 6.283185307179586;
constexpr double kTicksPerRev = 4096.0;
constexpr double kRadPerTick = kTwoPi / kTicksPerRev;
constexpr double kRadPerSecPerVelocityUnit = 0.229 * kTwoPi / 60.0;  // 0.229 rpm
constexpr double kAmpsPerCurrentUnit = 2.69e-3;                     // 2.69 mA
constexpr double kSecondsPerWatchdogUnit = 0.020;                   // 20 ms
constexpr double kSecondsPerReturnDelayUnit = 2e-6;                 // 2 us

// Operating Mode (11) values.
constexpr std::uint8_t kModeCurrent = 0;
constexpr std::uint8_t kModeVelocity = 1;
constexpr std::uint8_t kModePosition = 3;
constexpr std::uint8_t kModeExtendedPosition = 4;
constexpr std::uint8_t kModeCurrentBasedPosition = 5;
constexpr std::uint8_t kModePwm = 16;

// Baud Rate (8) register values and the rates they select.
struct BaudEntry {
  std::uint8_t value;
  int bits_per_second;
};
constexpr std::array<BaudEntry, 8> kBaudTable = {{{0, 9600},
                                                  {1, 57600},
                                                  {2, 115200},
                                                  {3, 1000000},
                                                  {4, 2000000},
                                                  {5, 3000000},
                                                  {6, 4000000},
                                                  {7, 4500000}}};

using A = Access;
using M = Area;
// clang-format off
constexpr Register kModelNumber        {"model_number",          0, 2, A::kRead,      M::kEeprom, false, kModelNumberW350, 0};
constexpr Register kModelInformation   {"model_information",     2, 4, A::kRead,      M::kEeprom, false, 0, 0};
constexpr Register kFirmwareVersion    {"firmware_version",      6, 1, A::kRead,      M::kEeprom, false, 45, 0};
constexpr Register kId                 {"id",                    7, 1, A::kReadWrite, M::kEeprom, false, 1, 0};
constexpr Register kBaudRate           {"baud_rate",             8, 1, A::kReadWrite, M::kEeprom, false, 1, 0};
constexpr Register kReturnDelayTime    {"return_delay_time",     9, 1, A::kReadWrite, M::kEeprom, false, 250, kSecondsPerReturnDelayUnit};
constexpr Register kDriveMode          {"drive_mode",           10, 1, A::kReadWrite, M::kEeprom, false, 0, 0};
constexpr Register kOperatingMode      {"operating_mode",       11, 1, A::kReadWrite, M::kEeprom, false, kModePosition, 0};
constexpr Register kSecondaryId        {"secondary_id",         12, 1, A::kReadWrite, M::kEeprom, false, 255, 0};
constexpr Register kProtocolType       {"protocol_type",        13, 1, A::kReadWrite, M::kEeprom, false, 2, 0};
constexpr Register kHomingOffset       {"homing_offset",        20, 4, A::kReadWrite, M::kEeprom, true,  0, kRadPerTick};
constexpr Register kMovingThreshold    {"moving_threshold",     24, 4, A::kReadWrite, M::kEeprom, false, 10, kRadPerSecPerVelocityUnit};
constexpr Register kTemperatureLimit   {"temperature_limit",    31, 1, A::kReadWrite, M::kEeprom, false, 80, 1.0};
constexpr Register kMaxVoltageLimit    {"max_voltage_limit",    32, 2, A::kReadWrite, M::kEeprom, false, 160, 0.1};
constexpr Register kMinVoltageLimit    {"min_voltage_limit",    34, 2, A::kReadWrite, M::kEeprom, false, 95, 0.1};
constexpr Register kPwmLimit           {"pwm_limit",            36, 2, A::kReadWrite, M::kEeprom, false, 885, 0};
constexpr Register kCurrentLimit       {"current_limit",        38, 2, A::kReadWrite, M::kEeprom, false, 1193, kAmpsPerCurrentUnit};
constexpr Register kVelocityLimit      {"velocity_limit",       44, 4, A::kReadWrite, M::kEeprom, false, 200, kRadPerSecPerVelocityUnit};
constexpr Register kMaxPositionLimit   {"max_position_limit",   48, 4, A::kReadWrite, M::kEeprom, false, 4095, kRadPerTick};
constexpr Register kMinPositionLimit   {"min_position_limit",   52, 4, A::kReadWrite, M::kEeprom, false, 0, kRadPerTick};
constexpr Register kShutdown           {"shutdown",             63, 1, A::kReadWrite, M::kEeprom, false, 52, 0};
constexpr Register kTorqueEnable       {"torque_enable",        64, 1, A::kReadWrite, M::kRam,    false, 0, 0};
constexpr Register kLed                {"led",                  65, 1, A::kReadWrite, M::kRam,    false, 0, 0};
constexpr Register kStatusReturnLevel  {"status_return_level",  68, 1, A::kReadWrite, M::kRam,    false, 2, 0};
constexpr Register kRegisteredInstr    {"registered_instruction",69,1, A::kRead,      M::kRam,    false, 0, 0};
constexpr Register kHardwareErrorStatus{"hardware_error_status",70, 1, A::kRead,      M::kRam,    false, 0, 0};
constexpr Register kVelocityIGain      {"velocity_i_gain",      76, 2, A::kReadWrite, M::kRam,    false, 1920, 0};
constexpr Register kVelocityPGain      {"velocity_p_gain",      78, 2, A::kReadWrite, M::kRam,    false, 100, 0};
constexpr Register kPositionDGain      {"position_d_gain",      80, 2, A::kReadWrite, M::kRam,    false, 0, 0};
constexpr Register kPositionIGain      {"position_i_gain",      82, 2, A::kReadWrite, M::kRam,    false, 0, 0};
constexpr Register kPositionPGain      {"position_p_gain",      84, 2, A::kReadWrite, M::kRam,    false, 800, 0};
constexpr Register kFeedforward2ndGain {"feedforward_2nd_gain", 88, 2, A::kReadWrite, M::kRam,    false, 0, 0};
constexpr Register kFeedforward1stGain {"feedforward_1st_gain", 90, 2, A::kReadWrite, M::kRam,    false, 0, 0};
constexpr Register kBusWatchdog        {"bus_watchdog",         98, 1, A::kReadWrite, M::kRam,    true,  0, kSecondsPerWatchdogUnit};
constexpr Register kGoalPwm            {"goal_pwm",            100, 2, A::kReadWrite, M::kRam,    true,  885, 0};
constexpr Register kGoalCurrent        {"goal_current",        102, 2, A::kReadWrite, M::kRam,    true,  1193, kAmpsPerCurrentUnit};
constexpr Register kGoalVelocity       {"goal_velocity",       104, 4, A::kReadWrite, M::kRam,    true,  0, kRadPerSecPerVelocityUnit};
constexpr Register kProfileAcceleration{"profile_acceleration",108, 4, A::kReadWrite, M::kRam,    false, 0, 0};
constexpr Register kProfileVelocity    {"profile_velocity",    112, 4, A::kReadWrite, M::kRam,    false, 0, kRadPerSecPerVelocityUnit};
constexpr Register kGoalPosition       {"goal_position",       116, 4, A::kReadWrite, M::kRam,    true,  0, kRadPerTick};
constexpr Register kRealtimeTick       {"realtime_tick",       120, 2, A::kRead,      M::kRam,    false, 0, 1e-3};
constexpr Register kMoving             {"moving",              122, 1, A::kRead,      M::kRam,    false, 0, 0};
constexpr Register kMovingStatus       {"moving_status",       123, 1, A::kRead,      M::kRam,    false, 0, 0};
constexpr Register kPresentPwm         {"present_pwm",         124, 2, A::kRead,      M::kRam,    true,  0, 0};
constexpr Register kPresentCurrent     {"present_current",     126, 2, A::kRead,      M::kRam,    true,  0, kAmpsPerCurrentUnit};
constexpr Register kPresentVelocity    {"present_velocity",    128, 4, A::kRead,      M::kRam,    true,  0, kRadPerSecPerVelocityUnit};
constexpr Register kPresentPosition    {"present_position",    132, 4, A::kRead,      M::kRam,    true,  0, kRadPerTick};
constexpr Register kVelocityTrajectory {"velocity_trajectory", 136, 4, A::kRead,      M::kRam,    true,  0, kRadPerSecPerVelocityUnit};
constexpr Register kPositionTrajectory {"position_trajectory", 140, 4, A::kRead,      M::kRam,    true,  0, kRadPerTick};
constexpr Register kPresentInputVoltage{"present_input_voltage",144,2, A::kRead,      M::kRam,    false, 120, 0.1};
constexpr Register kPresentTemperature {"present_temperature", 146, 1, A::kRead,      M::kRam,    false, 30, 1.0};
// clang-format on

constexpr std::array<Register, 51> kRegisters = {
    kModelNumber, kModelInformation, kFirmwareVersion, kId, kBaudRate, kReturnDelayTime, kDriveMode,
    kOperatingMode, kSecondaryId, kProtocolType, kHomingOffset, kMovingThreshold, kTemperatureLimit,
    kMaxVoltageLimit, kMinVoltageLimit, kPwmLimit, kCurrentLimit, kVelocityLimit, kMaxPositionLimit,
    kMinPositionLimit, kShutdown, kTorqueEnable, kLed, kStatusReturnLevel, kRegisteredInstr,
    kHardwareErrorStatus, kVelocityIGain, kVelocityPGain, kPositionDGain, kPositionIGain, kPositionPGain,
    kFeedforward2ndGain, kFeedforward1stGain, kBusWatchdog, kGoalPwm, kGoalCurrent, kGoalVelocity,
    kProfileAcceleration, kProfileVelocity, kGoalPosition, kRealtimeTick, kMoving, kMovingStatus,
    kPresentPwm, kPresentCurrent, kPresentVelocity, kPresentPosition, kVelocityTrajectory,
    kPositionTrajectory, kPresentInputVoltage, kPresentTemperature};

// Bytes of the modelled table (through Present Temperature); addresses beyond are a data range error.
constexpr std::size_t kTableSize = 147;

// The register starting at `address`, or nullptr.
const Register* find_register(std::uint16_t address) noexcept;
const Register* find_register_by_name(std::string_view name) noexcept;
// The register covering byte `address` (start or inside), or nullptr for a reserved byte.
const Register* register_covering(std::uint16_t address) noexcept;
// Baud Rate register value for a bit rate; -1 if the XM430 has none.
int baud_register_value(int bits_per_second) noexcept;

}  // namespace xm430
}  // namespace fg::hw_driver::dxl
