// Real-time scheduling for the bus loop: SCHED_FIFO at a given priority for the calling thread, as labs
// run servo drivers, so a busy desktop cannot delay a reply deadline. Needs CAP_SYS_NICE (or root, or an
// rtprio limit in /etc/security/limits.conf); without it the driver still runs, with normal scheduling.
#pragma once

#include <string>

namespace fg::hw_driver {

// Returns true on success; otherwise false with the reason in *why.
bool set_realtime_priority(int priority, std::string* why);

}  // namespace fg::hw_driver
