#include "fg/common/realtime.hpp"

#include "fg/common/log.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace fg {

bool set_thread_realtime_priority(int priority, std::string* why) {
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority != 0 && (priority < lo || priority > hi)) {
    if (why) *why = "SCHED_FIFO priority must be 0 (normal) or in " + std::to_string(lo) + ".." + std::to_string(hi);
    return false;
  }
  sched_param p{};
  p.sched_priority = priority;
  const int policy = priority == 0 ? SCHED_OTHER : SCHED_FIFO;
  const int rc = pthread_setschedparam(pthread_self(), policy, &p);
  if (rc != 0) {
    if (why) *why = "SCHED_FIFO " + std::to_string(priority) + " refused: " + std::strerror(rc);
    return false;
  }
  return true;
}

}  // namespace fg

namespace fg {

bool apply_rt_priority_flag(int priority) {
  if (priority == 0) return true;
  std::string why;
  if (!set_thread_realtime_priority(priority, &why)) {
    FG_LOG_ERROR("cannot set real-time priority %d: %s", priority, why.c_str());
    return false;
  }
  FG_LOG_INFO("running at SCHED_FIFO priority %d", priority);
  return true;
}

}  // namespace fg
