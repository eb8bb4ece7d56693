// Publishes a schedule of perturbations (force/torque pulses on the object) on PERTURBATION, as a poking
// device would. In lockstep (--clock sim) it is a participant, so pulses start at exact simulated times.
//
//   fg_perturb --schedule "t:fx,fy,fz[,tx,ty,tz][:duration];..." [--clock real|sim] [--lcm-url URL] [--check]
//
// t in s of stack time since this tool's first tick, forces in N and torques in N m (hand frame),
// duration in s (default 0.2). Exits 0 after the last pulse, 2 on a bad schedule. --check only parses
// the schedule and exits (launch.sh runs it before it starts any process).
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/log.hpp"
#include "fg/common/parse.hpp"
#include "fg/common/shutdown.hpp"
#include "fg/common/validate.hpp"
#include "fglcm/health_t.hpp"
#include "fglcm/perturbation_t.hpp"

namespace {
using namespace fg;

struct Pulse {
  double t = 0.0;
  fglcm::perturbation_t msg{};
};

std::vector<Pulse> parse_schedule(const std::string& text) {
  std::vector<Pulse> out;
  std::stringstream ss(text);
  std::string entry;
  while (std::getline(ss, entry, ';')) {
    if (entry.empty()) continue;
    const auto c1 = entry.find(':');
    if (c1 == std::string::npos) throw std::invalid_argument("'" + entry + "': expected t:fx,fy,fz[:duration]");
    const auto c2 = entry.find(':', c1 + 1);
    Pulse p;
    p.t = parse_numbers(entry.substr(0, c1), 1, "'" + entry + "': time")[0];
    const auto f = parse_numbers(entry.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1), 0,
                                 "'" + entry + "': forces");
    if (f.size() != 3 && f.size() != 6) throw std::invalid_argument("'" + entry + "': 3 forces or 3 forces + 3 torques");
    for (int i = 0; i < 3; ++i) p.msg.force[i] = f[static_cast<size_t>(i)];
    if (f.size() == 6)
      for (int i = 0; i < 3; ++i) p.msg.torque[i] = f[static_cast<size_t>(3 + i)];
    p.msg.duration = c2 == std::string::npos ? 0.2 : parse_numbers(entry.substr(c2 + 1), 1, "'" + entry + "': duration")[0];
    p.msg.id = static_cast<int64_t>(out.size()) + 1;
    std::string why;
    if (!(p.t >= 0.0) || !validate(p.msg, &why))
      throw std::invalid_argument("'" + entry + "': " + (why.empty() ? "negative time" : why));
    out.push_back(p);
  }
  if (out.empty()) throw std::invalid_argument("empty schedule");
  std::sort(out.begin(), out.end(), [](const Pulse& a, const Pulse& b) { return a.t < b.t; });
  return out;
}

int do_main(int argc, char** argv) {
  log::set_process_name("fg_perturb");
  std::string schedule, clock = "real", url;
  CLI::App app{"publish a schedule of perturbations on PERTURBATION"};
  app.add_option("--schedule", schedule, "t:fx,fy,fz[,tx,ty,tz][:duration];...  (s, N, N m, s)")->required();
  app.add_option("--clock", clock, "real | sim (lockstep participant)")->check(CLI::IsMember({"real", "sim"}));
  app.add_option("--lcm-url", url, "LCM URL");
  bool check = false;
  app.add_flag("--check", check, "only check the schedule, print how many pulses it has, and exit");
  std::vector<Pulse> pulses;
  try {
    app.parse(argc, argv);
    pulses = parse_schedule(schedule);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    FG_LOG_ERROR("bad schedule: %s", e.what());
    return 2;
  }
  if (check) {
    std::printf("schedule ok: %zu pulse(s)\n", pulses.size());
    return 0;
  }
  install_shutdown_handlers();
  Bus bus(url);
  TickSourceOptions o;
  o.mode = parse_clock_mode(clock);
  o.rate_hz = 100.0;
  o.participant = fglcm::health_t::PROC_TOOL;
  auto ticks = make_tick_source(bus, o);
  TickSource::Tick t;
  int64_t t0 = -1;
  size_t next = 0;
  while (next < pulses.size() && ticks->next(&t)) {
    if (t0 < 0) t0 = t.utime;
    while (next < pulses.size() && (t.utime - t0) * 1e-6 >= pulses[next].t) {
      auto& m = pulses[next].msg;
      m.utime = t.utime;
      bus.publish(channels::kPerturbation, m);
      FG_LOG_INFO("pulse %lld at %.2f s: force (%.1f, %.1f, %.1f) N, torque (%.2f, %.2f, %.2f) N m for %.2f s",
                  static_cast<long long>(m.id), (t.utime - t0) * 1e-6, m.force[0], m.force[1], m.force[2], m.torque[0],
                  m.torque[1], m.torque[2], m.duration);
      ++next;
    }
    ticks->done();
  }
  ticks->leave();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("perturb", do_main, argc, argv, 3); }
