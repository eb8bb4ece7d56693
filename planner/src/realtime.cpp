#include "fg/planner/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace fg::planner {

bool set_thread_realtime_priority(int priority, std::string* why) {
  if (priority < 0 || priority > 99) {
    if (why) *why = "priority must be in 0..99";
    return false;
  }
  sched_param p{};
  p.sched_priority = priority;
  const int policy = priority == 0 ? SCHED_OTHER : SCHED_FIFO;
  const int rc = pthread_setschedparam(pthread_self(), policy, &p);
  if (rc != 0) {
    if (why) *why = std::string("pthread_setschedparam: ") + std::strerror(rc);
    return false;
  }
  return true;
}

}  // namespace fg::planner
