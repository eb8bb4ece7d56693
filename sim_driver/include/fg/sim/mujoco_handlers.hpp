// Headless MuJoCo error and warning handlers. MuJoCo's defaults wait for Enter on stdin; a driver must
// never do that. Errors are logged and end the process with kMujocoErrorExitCode (MuJoCo's state is not
// usable after an error, and its error callback must not return); warnings are logged and counted.
#pragma once

#include <cstdint>

namespace fg::sim {

inline constexpr int kMujocoErrorExitCode = 70;

// Installs the handlers (idempotent, process-wide).
void install_headless_mujoco_handlers();

// Warnings MuJoCo has reported through mju_user_warning since the process started.
int64_t mujoco_warning_count();

// Checks that the MuJoCo library this binary runs on is the one it was compiled against;
// returns false (and logs) on a mismatch.
bool check_mujoco_version();

}  // namespace fg::sim
