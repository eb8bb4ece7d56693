#include "fg/common/clock.hpp"

#include <cmath>
#include <stdexcept>

#include "fg/common/channels.hpp"
#include "fg/common/lockstep.hpp"
#include "fg/common/log.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/common/shutdown.hpp"
#include "fglcm/sim_ack_t.hpp"
#include "fglcm/sim_clock_t.hpp"

namespace fg {

ClockMode parse_clock_mode(const std::string& text) {
  if (text == "real") return ClockMode::kReal;
  if (text == "sim") return ClockMode::kSim;
  throw std::invalid_argument("clock mode must be 'real' or 'sim', not '" + text + "'");
}

const char* to_string(ClockMode mode) { return mode == ClockMode::kReal ? "real" : "sim"; }

int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace {

class RealTickSource final : public TickSource {
 public:
  RealTickSource(Bus& bus, double rate_hz)
      : bus_(bus),
        loop_(FixedRateLoop::from_rate(rate_hz, [this](FixedRateLoop::Clock::time_point deadline) {
          // Service the bus until the deadline, returning early on shutdown.
          while (!shutdown_requested() && FixedRateLoop::Clock::now() < deadline) {
            const auto slice = std::min(deadline, FixedRateLoop::Clock::now() + std::chrono::milliseconds(50));
            bus_.wait_until(slice);
          }
        })) {}

  bool next(Tick* tick) override {
    if (shutdown_requested()) return false;
    loop_.wait_next();
    bus_.poll();
    if (shutdown_requested()) return false;
    tick->utime = wall_utime();
    tick->index = index_++;
    return true;
  }
  void done() override {}
  int64_t now_utime() const override { return wall_utime(); }
  bool lockstep() const override { return false; }
  int64_t overruns() const override { return loop_.overruns(); }
  std::string stop_reason() const override { return shutdown_requested() ? "shutdown requested" : ""; }
  void service(std::chrono::microseconds budget) override {
    bus_.wait_until(std::chrono::steady_clock::now() + budget, true);
  }
  void leave() override {}

 private:
  Bus& bus_;
  FixedRateLoop loop_;
  int64_t index_ = 0;
};

class LockstepTickSource final : public TickSource {
 public:
  LockstepTickSource(Bus& bus, const TickSourceOptions& o)
      : bus_(bus),
        period_us_(static_cast<int64_t>(std::llround(1e6 / o.rate_hz))),
        participant_(o.participant),
        master_timeout_(std::chrono::microseconds(static_cast<int64_t>(o.master_timeout_s * 1e6))),
        clock_sub_(bus, channels::kSimClock) {
    if (period_us_ <= 0) throw std::invalid_argument("tick rate too high");
    clock_sub_.set_callback([this](const fglcm::sim_clock_t& m) { on_clock(m); });
  }

  bool next(Tick* tick) override {
    auto last_heard = std::chrono::steady_clock::now();
    for (;;) {
      if (shutdown_requested()) {
        reason_ = "shutdown requested";
        return false;
      }
      if (pending_) {
        pending_ = false;
        last_heard = std::chrono::steady_clock::now();
        if (current_.utime >= next_due_) {
          // Due: hand the tick to the process; it acknowledges through done().
          tick->utime = current_.utime;
          tick->index = index_++;
          while (next_due_ <= current_.utime) next_due_ += period_us_;
          in_tick_ = true;
          return true;
        }
        // Not due: the master does not wait for us (our last ack said when we are next due), so no answer.
        continue;
      }
      bus_.wait_for(std::chrono::milliseconds(50));
      if (std::chrono::steady_clock::now() - last_heard > master_timeout_) {
        reason_ = "lockstep clock master silent for " +
                  std::to_string(std::chrono::duration_cast<std::chrono::seconds>(master_timeout_).count()) + " s";
        return false;
      }
    }
  }
  void done() override {
    if (in_tick_) {
      in_tick_ = false;
      ack();
    }
  }
  int64_t now_utime() const override { return current_.utime; }
  bool lockstep() const override { return true; }
  int64_t overruns() const override { return 0; }
  std::string stop_reason() const override { return reason_; }
  void service(std::chrono::microseconds budget) override {
    // Ticks that arrive meanwhile cannot be newer than the one being worked on (the master waits for our
    // ack), so only ordinary messages are handled here.
    bus_.wait_until(std::chrono::steady_clock::now() + budget, true);
  }
  void leave() override {
    in_tick_ = false;
    next_due_ = kLeavingUtime;
    ack();
    left_ = true;
  }

 private:
  void on_clock(const fglcm::sim_clock_t& m) {
    if (left_) return;
    if (m.tick == kRollCallTick) {
      // The master's roll call before the run: ready (the process handles messages only once it waits
      // for its first tick, with its subscriptions made). Ignored once the run has started.
      if (have_tick_) return;
      fglcm::sim_ack_t a{};
      a.tick = kRollCallTick;
      a.participant = participant_;
      bus_.publish(channels::kSimAck, a);
      return;
    }
    if (have_tick_ && m.tick == current_.tick && m.utime == current_.utime) {
      // A repeat of the current tick (the master re-sends until everyone answered): answer again if the
      // work for it is already done.
      if (!in_tick_ && !pending_) ack();
      return;
    }
    if (have_tick_ && (m.tick < current_.tick || m.utime < current_.utime)) {
      // The master restarted (a new run): restart the schedule.
      next_due_ = 0;
    }
    current_ = m;
    have_tick_ = true;
    pending_ = true;
  }
  void ack() {
    fglcm::sim_ack_t a{};
    a.utime = current_.utime;
    a.tick = current_.tick;
    a.participant = participant_;
    a.next_due_utime = std::max(next_due_, current_.utime);
    bus_.publish(channels::kSimAck, a);
  }

  Bus& bus_;
  int64_t period_us_;
  int8_t participant_;
  std::chrono::microseconds master_timeout_;
  SafeSubscriber<fglcm::sim_clock_t> clock_sub_;
  fglcm::sim_clock_t current_{};
  bool have_tick_ = false;
  bool pending_ = false;
  bool in_tick_ = false;
  int64_t next_due_ = 0;
  int64_t index_ = 0;
  std::string reason_;
  bool left_ = false;
};

}  // namespace

std::unique_ptr<TickSource> make_tick_source(Bus& bus, const TickSourceOptions& options) {
  if (!(options.rate_hz > 0.0)) throw std::invalid_argument("tick rate must be > 0 Hz");
  if (options.mode == ClockMode::kReal) return std::make_unique<RealTickSource>(bus, options.rate_hz);
  return std::make_unique<LockstepTickSource>(bus, options);
}

}  // namespace fg
