// A small bus probe for scripts and tests: publishes health_t heartbeats, or counts the messages that
// arrive on a channel.
//
//   fg_bus_probe publish --count N [--rate HZ] [--channel HEALTH] [--lcm-url URL]
//   fg_bus_probe count --seconds S [--channel HEALTH] [--lcm-url URL]   (prints "received=N")
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/health.hpp"
#include "fg/common/log.hpp"

namespace {

class Counter {
 public:
  void on(const lcm::ReceiveBuffer*, const std::string&) { ++n; }
  long n = 0;
};

int do_main(int argc, char** argv) {
  fg::log::set_process_name("fg_bus_probe");
  CLI::App app{"publish heartbeats on, or count messages of, an LCM bus"};
  app.require_subcommand(1);
  std::string url;
  app.add_option("--lcm-url", url, "LCM URL (default $LCM_DEFAULT_URL or udpm ttl=0)");
  auto* pub = app.add_subcommand("publish", "publish health_t heartbeats on HEALTH");
  int count = 10;
  double rate = 100.0;
  pub->add_option("--count", count, "messages to publish")->check(CLI::Range(1, 1000000));
  pub->add_option("--rate", rate, "messages per second, Hz")->check(CLI::Range(1.0, 100000.0));
  std::string pub_channel(fg::channels::kHealth);
  pub->add_option("--channel", pub_channel, "channel to publish the heartbeats on (a stand-in for another stack's traffic)");
  auto* cnt = app.add_subcommand("count", "count messages on a channel");
  double seconds = 1.0;
  std::string channel(fg::channels::kHealth);
  cnt->add_option("--seconds", seconds, "how long to listen, s")->check(CLI::Range(0.01, 3600.0));
  cnt->add_option("--channel", channel, "channel to count");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  fg::Bus bus(url);
  if (pub->parsed()) {
    fglcm::health_t h{};
    h.process = fglcm::health_t::PROC_TOOL;
    fg::set_text(h.text, "bus probe");
    const auto period = std::chrono::duration<double>(1.0 / rate);
    auto next = std::chrono::steady_clock::now();
    for (int i = 0; i < count; ++i) {
      h.utime = fg::wall_utime();
      h.messages_received = i;
      bus.publish(pub_channel, h);
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    std::printf("published=%d\n", count);
    return 0;
  }
  Counter c;
  bus.lcm().subscribe(channel, &Counter::on, &c);
  bus.wait_until(std::chrono::steady_clock::now() +
                 std::chrono::microseconds(static_cast<int64_t>(seconds * 1e6)));
  std::printf("received=%ld\n", c.n);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("bus_probe", do_main, argc, argv, 3); }
