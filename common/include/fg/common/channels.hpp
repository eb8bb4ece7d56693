// The one list of LCM channels: name, message type, nominal rate and publisher. Code refers to channels
// only through these constants; docs/ARCHITECTURE.md carries the same table (a test checks they agree,
// and that every type in the table is a type in lcmtypes/).
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace fg::channels {

struct ChannelInfo {
  std::string_view name;       // LCM channel name
  std::string_view type;       // lcmtypes/ type name (package fglcm)
  std::string_view rate;       // nominal rate, human readable ("60 Hz", "on request")
  std::string_view publisher;  // owning process
  std::string_view subscribers;
  std::string_view purpose;
};

inline constexpr std::string_view kHandCommand = "HAND_COMMAND";
inline constexpr std::string_view kHandStatus = "HAND_STATUS";
inline constexpr std::string_view kObjectPose = "OBJECT_POSE";
inline constexpr std::string_view kSimTruth = "SIM_TRUTH";
inline constexpr std::string_view kPlanRequest = "PLAN_REQUEST";
inline constexpr std::string_view kPlan = "PLAN";
inline constexpr std::string_view kTaskGoal = "TASK_GOAL";
inline constexpr std::string_view kControllerStatus = "CONTROLLER_STATUS";
inline constexpr std::string_view kPerturbation = "PERTURBATION";
inline constexpr std::string_view kHealth = "HEALTH";
inline constexpr std::string_view kSimClock = "SIM_CLOCK";
inline constexpr std::string_view kSimAck = "SIM_ACK";
inline constexpr std::string_view kCameraPreview = "CAMERA_PREVIEW";

// Nominal rates used by the processes (Hz).
inline constexpr double kHandStatusRateHz = 200.0;   // servo-bus rate (Dynamixel SyncRead cycle)
inline constexpr double kTrackerRateHz = 60.0;       // camera / tracker frame rate
inline constexpr double kControlRateHz = 60.0;       // controller tick, aligned with tracker frames
inline constexpr double kHealthRateHz = 1.0;
inline constexpr double kPreviewRateHz = 5.0;

const std::array<ChannelInfo, 13>& table();

// Renders table() as the markdown table that docs/ARCHITECTURE.md holds.
std::string markdown_table();

}  // namespace fg::channels
