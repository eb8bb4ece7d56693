#include "fg/hw_driver/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace fg::hw_driver {

bool set_realtime_priority(int priority, std::string* why) {
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    if (why) *why = "SCHED_FIFO priority must be in " + std::to_string(lo) + ".." + std::to_string(hi);
    return false;
  }
  sched_param sp{};
  sp.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc != 0) {
    if (why) *why = std::string("SCHED_FIFO ") + std::to_string(priority) + " refused: " + std::strerror(rc);
    return false;
  }
  return true;
}

}  // namespace fg::hw_driver
