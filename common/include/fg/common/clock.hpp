// Clocks and tick sources: how every process knows the time and when to do its periodic work, in both
// clock modes (docs/ARCHITECTURE.md "Clocks"):
//
//  real  Stack time is wall time (microseconds since the Unix epoch). A process's periodic work runs on a
//        FixedRateLoop (absolute steady_clock deadlines) while its bus is serviced between ticks.
//  sim   Lockstep. sim_driver is the clock master: stack time is simulated time (microseconds since the
//        simulation started). The master publishes sim_clock_t ticks; every participant handles each tick
//        (doing its work when one of its periods is due), then acknowledges it with sim_ack_t carrying the
//        simulated time it next needs a tick at. The master steps physics only after every participant has
//        acknowledged, and steps exactly to the earliest time anyone needs next. Runs are deterministic
//        and as fast as the slowest participant allows.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "fg/common/bus.hpp"
#include "fg/common/rate_loop.hpp"

namespace fg {

enum class ClockMode { kReal, kSim };
// "real" or "sim"; throws std::invalid_argument otherwise.
ClockMode parse_clock_mode(const std::string& text);
const char* to_string(ClockMode mode);

// Wall time in microseconds since the Unix epoch (what LCM tools call utime).
int64_t wall_utime();

class TickSource {
 public:
  struct Tick {
    int64_t utime = 0;  // stack time of this tick, microseconds
    int64_t index = 0;  // ticks of this source so far, from 0
  };
  virtual ~TickSource() = default;
  // Blocks until this source's next tick is due, servicing the bus meanwhile. Returns false when the
  // process should stop: shutdown was requested, or (lockstep) the clock master went silent.
  virtual bool next(Tick* tick) = 0;
  // Marks the current tick's work finished (lockstep: acknowledges it to the master).
  virtual void done() = 0;
  // Current stack time, microseconds.
  virtual int64_t now_utime() const = 0;
  virtual bool lockstep() const = 0;
  // Ticks whose deadline was missed (real time) - a lockstep source never overruns.
  virtual int64_t overruns() const = 0;
  // Why next() returned false, empty otherwise.
  virtual std::string stop_reason() const = 0;
  // Services the bus for up to `budget` of wall time without blocking the lockstep (used while a tick
  // waits for a reply that must arrive before it is done, e.g. a plan).
  virtual void service(std::chrono::microseconds budget) = 0;
  // Leaves the run for good (lockstep: tells the master not to wait for this process any more).
  virtual void leave() = 0;
};

struct TickSourceOptions {
  ClockMode mode = ClockMode::kReal;
  double rate_hz = 60.0;           // how often this process's work is due, Hz
  int8_t participant = 0;          // health_t::PROC_* (lockstep identity)
  double master_timeout_s = 10.0;  // lockstep: wall seconds without a tick before giving up
};

std::unique_ptr<TickSource> make_tick_source(Bus& bus, const TickSourceOptions& options);

}  // namespace fg
