#include "fg/common/channels.hpp"

#include <string>

namespace fg::channels {

const std::array<ChannelInfo, 13>& table() {
  static const std::array<ChannelInfo, 13> kTable = {{
      {kHandCommand, "hand_command_t", "60 Hz", "controller", "sim_driver or hw_driver",
       "motor goals, torque enable, current limits"},
      {kHandStatus, "hand_status_t", "200 Hz", "sim_driver or hw_driver", "controller",
       "what the servos report, plus driver health"},
      {kObjectPose, "object_pose_t", "60 Hz", "tracker_sim", "controller",
       "6D pose estimate with capture time and quality"},
      {kSimTruth, "sim_truth_t", "200 Hz; lockstep: 60 Hz, at the camera's frame ticks", "sim_driver", "tracker_sim (render), scoring",
       "ground truth: object and hand geom poses; never read by the controller"},
      {kPlanRequest, "plan_request_t", "per modal action", "controller", "planner",
       "plan from the current pose to the goal"},
      {kPlan, "plan_t", "per request", "planner", "controller", "modal actions and waypoints"},
      {kTaskGoal, "task_goal_t", "on request", "launcher, tools", "controller", "goal pose or face"},
      {kControllerStatus, "controller_status_t", "60 Hz", "controller", "launcher, lcm-spy, scoring",
       "phase, mode, error to goal, adaptive step, overruns"},
      {kPerturbation, "perturbation_t", "on request", "launcher, tools", "sim_driver",
       "force/torque pulse on the object"},
      {kHealth, "health_t", "1 Hz and on change", "every process", "launcher, lcm-spy",
       "severity, fault code and text, message and overrun counts"},
      {kSimClock, "sim_clock_t", "at each lockstep tick a participant is due at (60 Hz); before the run, the roll call (tick INT64_MAX) every 0.2 s", "sim_driver (--clock sim)", "lockstep participants",
       "simulated time, the clock master's tick"},
      {kSimAck, "sim_ack_t", "per due tick, per participant (60 Hz each), and once per roll call", "lockstep participants", "sim_driver",
       "tick done, and when the participant is next due"},
      {kCameraPreview, "camera_preview_t", "5 Hz", "tracker_sim", "lcm-spy, tools",
       "downsampled colour and depth for monitoring"},
  }};
  return kTable;
}

std::string markdown_table() {
  std::string out = "| channel | type | rate | publisher | subscribers | purpose |\n";
  out += "|---|---|---|---|---|---|\n";
  for (const auto& c : table()) {
    out += "| `" + std::string(c.name) + "` | `" + std::string(c.type) + "` | " + std::string(c.rate) +
           " | " + std::string(c.publisher) + " | " + std::string(c.subscribers) + " | " +
           std::string(c.purpose) + " |\n";
  }
  return out;
}

}  // namespace fg::channels
