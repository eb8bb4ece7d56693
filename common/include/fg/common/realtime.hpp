// Real-time scheduling for a process's fixed-rate thread: SCHED_FIFO at a priority, as a deployment on
// the real hand runs its control loops. Needs root or CAP_SYS_NICE; where it is refused the caller says so
// and runs with normal scheduling.
#pragma once

#include <string>

namespace fg {

// Sets the calling thread's policy: SCHED_FIFO at `priority` (1..99), or back to SCHED_OTHER for 0.
// Threads created afterwards inherit it. Returns false, with the reason in *why, when it is refused or
// the priority is out of range.
bool set_thread_realtime_priority(int priority, std::string* why);

}  // namespace fg

namespace fg {

// A process's --rt_priority flag: 0 leaves the scheduling alone; otherwise sets SCHED_FIFO on the calling
// thread and logs it. Returns false (after logging why) when it is refused: the process should exit 2.
bool apply_rt_priority_flag(int priority);

}  // namespace fg
