// Real-time scheduling for the calling thread: a request/reply service that must answer within 1 ms
// cannot wait behind a time-shared CPU queue (seen here: p99 wake-up delays of several ms under load).
// SCHED_FIFO needs CAP_SYS_NICE (or root); the kernel's RT throttling (sched_rt_runtime_us) still
// leaves the rest of the system 5% of each second. The planner thread blocks in poll() between
// requests, so it holds a CPU only while planning.
#pragma once

#include <string>

namespace fg::planner {

// priority 1..99 sets SCHED_FIFO at that priority; 0 restores SCHED_OTHER. Returns false with the
// reason in *why (e.g. no permission) and leaves the policy unchanged.
bool set_thread_realtime_priority(int priority, std::string* why);

}  // namespace fg::planner
