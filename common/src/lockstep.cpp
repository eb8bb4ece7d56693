#include "fg/common/lockstep.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "fg/common/channels.hpp"
#include "fg/common/log.hpp"
#include "fg/common/shutdown.hpp"
#include "fglcm/health_t.hpp"

namespace fg {

std::string process_name(int8_t proc) {
  switch (proc) {
    case fglcm::health_t::PROC_SIM_DRIVER: return "sim_driver";
    case fglcm::health_t::PROC_TRACKER: return "tracker_sim";
    case fglcm::health_t::PROC_PLANNER: return "planner";
    case fglcm::health_t::PROC_CONTROLLER: return "controller";
    case fglcm::health_t::PROC_HW_DRIVER: return "hw_driver";
    case fglcm::health_t::PROC_TOOL: return "tool";
    default: return "process#" + std::to_string(proc);
  }
}

int8_t parse_process_name(const std::string& name) {
  for (int8_t p = fglcm::health_t::PROC_SIM_DRIVER; p <= fglcm::health_t::PROC_TOOL; ++p) {
    if (process_name(p) == name) return p;
  }
  throw std::invalid_argument("unknown process name '" + name +
                              "' (sim_driver, tracker_sim, planner, controller, hw_driver, tool)");
}

LockstepMaster::LockstepMaster(Bus& bus, LockstepMasterOptions options)
    : bus_(bus), options_(std::move(options)), live_(options_.participants), acks_(bus, channels::kSimAck) {
  acks_.set_callback([this](const fglcm::sim_ack_t& a) {
    // A roll call's answer after the start (to a stray or hostile roll call) would hide when its sender
    // is next due.
    if (a.tick == kRollCallTick && started_) return;
    last_ack_[a.participant] = a;
    if (a.next_due_utime == kLeavingUtime) {
      const auto it = std::find(live_.begin(), live_.end(), a.participant);
      if (it != live_.end()) {
        FG_LOG_INFO("lockstep: %s left", process_name(a.participant).c_str());
        live_.erase(it);
      }
    }
  });
}

std::vector<int8_t> LockstepMaster::wait_for_participants() {
  using SteadyClock = std::chrono::steady_clock;
  const auto deadline =
      SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                               std::chrono::duration<double>(options_.startup_timeout_s));
  const auto resend = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(options_.resend_interval_s));
  fglcm::sim_clock_t call{};
  call.tick = kRollCallTick;
  call.next_utime = 1;
  auto heard = [this](int8_t p) {
    const auto it = last_ack_.find(p);
    return it != last_ack_.end() && it->second.tick == kRollCallTick;
  };
  auto last_send = SteadyClock::now() - resend;
  while (!std::all_of(live_.begin(), live_.end(), heard)) {
    const auto now = SteadyClock::now();
    if (shutdown_requested() || now > deadline) break;
    if (now - last_send >= resend) {
      bus_.publish(channels::kSimClock, call);
      last_send = now;
    }
    bus_.wait_for(std::chrono::milliseconds(5));
  }
  std::vector<int8_t> dropped;
  if (shutdown_requested()) return dropped;
  for (auto it = live_.begin(); it != live_.end();) {
    if (heard(*it)) {
      ++it;
      continue;
    }
    FG_LOG_ERROR("lockstep: %s did not answer the roll call within %.1f s: dropping it", process_name(*it).c_str(),
                 options_.startup_timeout_s);
    dropped.push_back(*it);
    ++dropped_total_;
    it = live_.erase(it);
  }
  return dropped;
}

LockstepMaster::Result LockstepMaster::tick(int64_t utime, int64_t tick, int64_t next_utime) {
  Result result;
  fglcm::sim_clock_t msg{};
  msg.utime = utime;
  msg.tick = tick;
  msg.next_utime = next_utime;
  using SteadyClock = std::chrono::steady_clock;
  const auto timeout = std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(
      started_ ? options_.ack_timeout_s : options_.startup_timeout_s));
  const auto resend = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(options_.resend_interval_s));
  const auto start = SteadyClock::now();
  auto last_send = start;

  // A participant must have answered this tick, unless it told us (in its last answer) that it is not due
  // before a later time: then nothing it does depends on this tick, and waiting for it would only cost a
  // round trip (with the 200 Hz status ticks that was most of the lockstep overhead).
  auto acked = [&](int8_t p) {
    const auto it = last_ack_.find(p);
    if (it == last_ack_.end()) return false;
    const auto& a = it->second;
    if (a.tick == tick && a.utime == utime) return true;
    return started_ && a.utime < utime && a.next_due_utime > utime;
  };
  std::vector<int8_t> due;  // participants this tick waits for, until each acks
  for (int8_t p : live_) {
    if (!acked(p)) due.push_back(p);
  }
  // A tick nobody is due at is not published at all: each datagram on udpm wakes every process on the
  // bus, and at the 200 Hz status ticks that was half of the lockstep traffic. With no participants the
  // clock is still published (a monitor can follow the simulated time).
  auto set_due = [&] {
    result.participants_due_utime = std::numeric_limits<int64_t>::max();
    for (int8_t p : live_) result.participants_due_utime = std::min(result.participants_due_utime, last_ack_[p].next_due_utime);
    result.earliest_due_utime = std::min(next_utime, result.participants_due_utime);
  };
  if (started_ && !live_.empty() && due.empty()) {
    set_due();
    return result;
  }
  bus_.publish(channels::kSimClock, msg);
  for (;;) {
    for (auto it = due.begin(); it != due.end();) {
      if (acked(*it)) {
        const double waited = std::chrono::duration<double>(SteadyClock::now() - start).count();
        WaitStats& w = wait_stats_[*it];
        ++w.waits;
        w.total_s += waited;
        w.max_s = std::max(w.max_s, waited);
        it = due.erase(it);
      } else {
        ++it;
      }
    }
    const bool all = std::all_of(live_.begin(), live_.end(), acked);
    if (all) break;
    if (shutdown_requested()) {
      result.stopped = true;
      return result;
    }
    const auto now = SteadyClock::now();
    if (now - start > timeout) {
      for (auto it = live_.begin(); it != live_.end();) {
        if (!acked(*it)) {
          FG_LOG_ERROR("lockstep: %s did not acknowledge tick %lld (t=%.3f s) within %.1f s: dropping it",
                       process_name(*it).c_str(), static_cast<long long>(tick), utime * 1e-6,
                       std::chrono::duration<double>(timeout).count());
          result.dropped.push_back(*it);
          ++dropped_total_;
          it = live_.erase(it);
        } else {
          ++it;
        }
      }
      break;
    }
    if (now - last_send > resend) {
      bus_.publish(channels::kSimClock, msg);
      last_send = now;
    }
    bus_.wait_for(std::chrono::milliseconds(2));
  }
  started_ = true;
  set_due();
  return result;
}

}  // namespace fg
