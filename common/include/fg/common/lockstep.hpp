// The clock master's half of lockstep (see clock.hpp): publish a tick, wait until every participant has
// acknowledged it, learn when each next needs a tick. Used by sim_driver with --clock sim.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fg/common/bus.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fglcm/sim_ack_t.hpp"
#include "fglcm/sim_clock_t.hpp"

namespace fg {

// A participant that sends an ack with this next_due_utime is leaving the run (it finished its job): the
// master stops waiting for it.
inline constexpr int64_t kLeavingUtime = INT64_MAX;

// The roll call before a run: the master publishes a sim_clock_t with this tick (utime 0) until every
// participant has answered with a sim_ack_t of the same tick; a participant answers it as it waits for
// its first tick, with its subscriptions made. The master publishes nothing of the run (the first truth
// and motor status included) before that: a participant that subscribed after the first truth was
// published saw its first tick without it, and the whole run shifted by a frame (two lockstep runs of
// one Fig. 9b seed ended differently).
inline constexpr int64_t kRollCallTick = INT64_MAX;

struct LockstepMasterOptions {
  std::vector<int8_t> participants;  // health_t::PROC_* that must acknowledge every tick
  double startup_timeout_s = 60.0;   // wall seconds to wait for everyone's first ack
  double ack_timeout_s = 5.0;        // wall seconds to wait for an ack later; then the participant is dropped
  double resend_interval_s = 0.2;    // re-publish an unanswered tick this often (a datagram can be lost)
};

class LockstepMaster {
 public:
  LockstepMaster(Bus& bus, LockstepMasterOptions options);

  struct Result {
    int64_t earliest_due_utime = 0;  // the earliest time any live participant next needs a tick
    int64_t participants_due_utime = 0;  // the earliest time any live participant next needs a tick (INT64_MAX: none)
    std::vector<int8_t> dropped;     // participants dropped during this tick (timed out)
    bool stopped = false;            // shutdown was requested while waiting
  };
  // Publishes tick `tick` at simulated time utime (next_utime: the master's own next tick time) and waits
  // for every live participant's acknowledgement. earliest_due_utime is min(next_utime, acks' next due).
  Result tick(int64_t utime, int64_t tick, int64_t next_utime);
  // Before the first tick: the roll call (kRollCallTick), until every participant has answered, at most
  // startup_timeout_s; returns those that did not (dropped, as a silent participant is at a tick).
  std::vector<int8_t> wait_for_participants();

  const std::vector<int8_t>& live() const { return live_; }
  int64_t dropped_total() const { return dropped_total_; }
  int64_t acks_rejected() const { return acks_.rejected(); }
  // How long the master waited for each participant at the ticks it was due (diagnostics of the rtf).
  struct WaitStats {
    int64_t waits = 0;      // ticks at which it was due
    double total_s = 0.0;   // wall time from the tick's publication to its ack, summed
    double max_s = 0.0;
  };
  const std::map<int8_t, WaitStats>& wait_stats() const { return wait_stats_; }

 private:
  Bus& bus_;
  LockstepMasterOptions options_;
  std::vector<int8_t> live_;
  std::map<int8_t, fglcm::sim_ack_t> last_ack_;
  SafeSubscriber<fglcm::sim_ack_t> acks_;
  bool started_ = false;
  std::map<int8_t, WaitStats> wait_stats_;
  int64_t dropped_total_ = 0;
};

// Names of health_t::PROC_* values ("sim_driver", "tracker_sim", "planner", "controller", "hw_driver",
// "tool") and back; parse throws std::invalid_argument on an unknown name.
std::string process_name(int8_t proc);
int8_t parse_process_name(const std::string& name);

}  // namespace fg
