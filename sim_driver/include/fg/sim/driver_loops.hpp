// The two clock modes of sim_driver as loops over a DriverNode (docs/ARCHITECTURE.md "Clocks").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fg/common/bus.hpp"
#include "fg/sim/driver_node.hpp"

namespace fg::sim {

struct LoopOptions {
  double duration_s = 0.0;            // simulated time to run, s (0 = until shutdown is requested)
  std::vector<int8_t> participants;   // lockstep: health_t::PROC_* that must acknowledge every tick
  double startup_timeout_s = 60.0;    // lockstep: wall s to wait for the first acknowledgements
  double ack_timeout_s = 5.0;         // lockstep: wall s to wait for a later acknowledgement
};

struct LoopReport {
  double sim_s = 0.0;
  double wall_s = 0.0;
  int64_t ticks = 0;        // lockstep ticks, or real-time loop ticks
  int64_t overruns = 0;     // real time: missed deadlines
  double skipped_s = 0.0;   // real time: simulated time skipped after falling more than 0.1 s behind
  int64_t participants_dropped = 0;
  // Lockstep: where the wall time went (the rest is start-up and bookkeeping).
  double physics_s = 0.0;  // stepping MuJoCo
  double publish_s = 0.0;  // building and publishing status and truth
  double wait_s = 0.0;     // waiting for the participants' acks (their work and the bus round trips)
  std::string waits;       // per participant: "name=waits/mean_ms/max_ms", space-separated
};

// Real time: a fixed-rate loop at the status rate steps physics (whole 1 ms steps) to the wall clock,
// servicing the bus between ticks; more than 0.1 s behind, it skips ahead rather than bursting.
LoopReport run_realtime(Bus& bus, DriverNode& node, double status_rate_hz, const LoopOptions& options);

// Lockstep clock master: at each tick publishes what is due, waits for the participants (commands are
// handled meanwhile), then steps exactly to the earliest time anyone needs next.
LoopReport run_lockstep(Bus& bus, DriverNode& node, const LoopOptions& options);

// Parses "controller,tracker_sim" (or "none") into health_t::PROC_* values; throws std::invalid_argument.
std::vector<int8_t> parse_participants(const std::string& list);

}  // namespace fg::sim
