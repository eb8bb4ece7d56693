#include "fg/sim/driver_loops.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include "fg/common/clock.hpp"
#include "fg/common/lockstep.hpp"
#include "fg/common/log.hpp"
#include "fg/common/rate_loop.hpp"
#include "fg/common/shutdown.hpp"

namespace fg::sim {

namespace {
using Clock = std::chrono::steady_clock;
}

std::vector<int8_t> parse_participants(const std::string& list) {
  std::vector<int8_t> out;
  if (list == "none") return out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(fg::parse_process_name(item));
  }
  return out;
}

LoopReport run_realtime(Bus& bus, DriverNode& node, double status_rate_hz, const LoopOptions& options) {
  LoopReport rep;
  auto loop = FixedRateLoop::from_rate(status_rate_hz, [&bus](Clock::time_point deadline) {
    while (!shutdown_requested() && Clock::now() < deadline) {
      bus.wait_until(std::min(deadline, Clock::now() + std::chrono::milliseconds(20)));
    }
  });
  const int64_t dt_us = 1000;  // whole physics steps in real time
  const auto wall0 = Clock::now();
  int64_t sim_origin = node.sim_utime();
  const int64_t sim0 = node.sim_utime();
  auto rtf_wall = wall0;
  int64_t rtf_sim = node.sim_utime();
  int64_t skipped_us = 0;
  while (!shutdown_requested()) {
    loop.wait_next();
    bus.poll();
    const int64_t wall_us = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - wall0).count();
    int64_t target = sim_origin + wall_us;
    if (target - node.sim_utime() > 100000) {
      skipped_us += target - node.sim_utime();
      sim_origin -= target - node.sim_utime();
      target = node.sim_utime();
    }
    target -= target % dt_us;
    node.advance_to(target);
    node.set_overruns(loop.overruns());
    node.tick(wall_utime());
    ++rep.ticks;
    const double elapsed = std::chrono::duration<double>(Clock::now() - rtf_wall).count();
    if (elapsed >= 1.0) {
      node.set_realtime_factor((node.sim_utime() - rtf_sim) * 1e-6 / elapsed);
      rtf_wall = Clock::now();
      rtf_sim = node.sim_utime();
    }
    if (options.duration_s > 0.0 && node.sim_utime() - sim0 >= static_cast<int64_t>(options.duration_s * 1e6)) break;
  }
  if (skipped_us > 0) FG_LOG_WARN("fell behind wall time; skipped %.3f s of simulation", skipped_us * 1e-6);
  rep.overruns = loop.overruns();
  rep.skipped_s = skipped_us * 1e-6;
  rep.sim_s = (node.sim_utime() - sim0) * 1e-6;
  rep.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return rep;
}

LoopReport run_lockstep(Bus& bus, DriverNode& node, const LoopOptions& options) {
  LoopReport rep;
  LockstepMasterOptions mo;
  mo.participants = options.participants;
  mo.startup_timeout_s = options.startup_timeout_s;
  mo.ack_timeout_s = options.ack_timeout_s;
  LockstepMaster master(bus, mo);
  const auto wall0 = Clock::now();
  const int64_t sim0 = node.sim_utime();
  auto rtf_wall = wall0;
  int64_t rtf_sim = node.sim_utime();
  const auto seconds_since = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  // SIM_TRUTH only where a participant is due (the camera renders that instant; 60 Hz is plenty for
  // scoring): at 4 kB a message, each woken reader on udpm made truth on every status tick the largest
  // single cost of a lockstep tick. With no participants (a bare simulation) it follows every tick.
  int64_t participants_due = 0;
  // Nothing of the run is published before every participant is subscribed (kRollCallTick).
  for (int8_t p : master.wait_for_participants()) {
    node.participant_dropped(process_name(p));
    ++rep.participants_dropped;
  }
  while (!shutdown_requested()) {
    auto t0 = Clock::now();
    node.tick(node.sim_utime(), options.participants.empty() || node.sim_utime() >= participants_due);
    rep.publish_s += seconds_since(t0);
    const int64_t own_next = node.next_status_utime();
    t0 = Clock::now();
    const auto result = master.tick(node.sim_utime(), rep.ticks++, own_next);
    rep.wait_s += seconds_since(t0);
    participants_due = result.participants_due_utime;
    if (result.stopped) break;
    for (int8_t p : result.dropped) {
      node.participant_dropped(process_name(p));
      ++rep.participants_dropped;
    }
    if (options.duration_s > 0.0 && node.sim_utime() - sim0 >= static_cast<int64_t>(options.duration_s * 1e6)) break;
    int64_t target = std::min(result.earliest_due_utime, own_next);
    if (target <= node.sim_utime()) target = own_next;
    t0 = Clock::now();
    node.advance_to(target);
    rep.physics_s += seconds_since(t0);
    const double elapsed = seconds_since(rtf_wall);
    if (elapsed >= 1.0) {
      node.set_realtime_factor((node.sim_utime() - rtf_sim) * 1e-6 / elapsed);
      rtf_wall = Clock::now();
      rtf_sim = node.sim_utime();
    }
  }
  rep.sim_s = (node.sim_utime() - sim0) * 1e-6;
  for (const auto& [p, w] : master.wait_stats()) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s%s=%lld/%.2f/%.1f", rep.waits.empty() ? "" : " ", process_name(p).c_str(),
                  static_cast<long long>(w.waits), w.waits > 0 ? 1e3 * w.total_s / static_cast<double>(w.waits) : 0.0,
                  1e3 * w.max_s);
    rep.waits += buf;
  }
  rep.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  if (rep.wall_s > 0) node.set_realtime_factor(rep.sim_s / rep.wall_s);
  return rep;
}

}  // namespace fg::sim
