// hw_driver_bench: the driver's two performance figures.
//  1. Bus time per cycle computed from the bytes on the wire (8N1: 10 bits a byte) at the bus rate: the
//     every-cycle SyncWrite of goal positions plus the SyncRead of present current/velocity/position for
//     four servos, and the worst cycle (plus the largest optional transaction). Budget: 2 ms at 1 Mbps.
//  2. The sustained cycle rate of the real driver code against four virtual XM430s on a pty, which
//     delay every reply by its wire time: free-running (as fast as it goes) and on a fixed-rate schedule.
// Exit code 0 when every figure meets its target, 1 otherwise, 2 on bad flags.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "fg/common/main_guard.hpp"
#include "fg/hw_driver/config.hpp"
#include "fg/hw_driver/driver_core.hpp"
#include "fg/hw_driver/dxl/units.hpp"
#include "fg/hw_driver/hand_bus.hpp"
#include "fg/common/realtime.hpp"
#include "fg/hw_driver/serial_port.hpp"
#include "fg/hw_driver/virtual_servo_bus.hpp"

namespace {

using fg::hw_driver::Clock;
namespace hw = fg::hw_driver;

struct Figures {
  double rate_hz = 0.0;
  double mean_us = 0.0, p99_us = 0.0, max_us = 0.0;
  double bytes_per_cycle = 0.0, max_bus_us = 0.0;
  long overruns = 0;
  long long bus_errors = 0;
  long cycles = 0;
};

Figures run(hw::HandDriver& driver, double seconds, double rate_hz) {
  std::vector<double> durations;
  double bytes = 0.0, max_bus = 0.0;
  std::int64_t seq = 0;
  const auto start = Clock::now();
  auto next = start;
  auto last_cmd = start - std::chrono::seconds(1);
  const auto period = rate_hz > 0.0 ? std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz))
                                    : Clock::duration::zero();
  long overruns = 0;
  const long long errors0 = driver.status().bus_errors;
  while (Clock::now() - start < std::chrono::duration<double>(seconds)) {
    const auto now = Clock::now();
    if (now - last_cmd > std::chrono::milliseconds(16)) {  // a 60 Hz controller sweeping the fingers
      last_cmd = now;
      const double t = std::chrono::duration<double>(now - start).count();
      hw::CommandIn c;
      c.seq = ++seq + 1000000 * static_cast<std::int64_t>(rate_hz);
      for (std::size_t m = 0; m < hw::kNumMotors; ++m) {
        c.goal_position[m] = 0.6 + 0.4 * std::sin(2.0 * t + static_cast<double>(m));
        c.torque_enable[m] = true;
        c.current_limit[m] = m == 0 && static_cast<int>(t) % 2 ? 0.9 : 0.0;  // changes now and then
      }
      driver.on_command(c, now);
    }
    driver.cycle(now);
    durations.push_back(driver.last_cycle().duration_us);
    bytes += static_cast<double>(driver.last_cycle().wire_bytes);
    max_bus = std::max(max_bus, driver.last_cycle().bus_time_us);
    if (rate_hz > 0.0) {
      next += period;
      if (Clock::now() > next) {
        ++overruns;
        while (next < Clock::now()) next += period;  // skip, never burst
      }
      std::this_thread::sleep_until(next);
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  Figures f;
  f.cycles = static_cast<long>(durations.size());
  f.rate_hz = static_cast<double>(durations.size()) / elapsed;
  double sum = 0.0;
  for (double d : durations) sum += d;
  f.mean_us = durations.empty() ? 0.0 : sum / static_cast<double>(durations.size());
  std::sort(durations.begin(), durations.end());
  if (!durations.empty()) {
    f.p99_us = durations[std::min(durations.size() - 1, durations.size() * 99 / 100)];
    f.max_us = durations.back();
  }
  f.bytes_per_cycle = durations.empty() ? 0.0 : bytes / static_cast<double>(durations.size());
  f.max_bus_us = max_bus;
  f.overruns = overruns;
  f.bus_errors = driver.status().bus_errors - errors0;
  return f;
}

std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "unknown";
  char buf[64] = {0};
  const bool ok = std::fgets(buf, sizeof buf, f) != nullptr;
  std::fclose(f);
  if (!ok) return "unknown";
  std::string s(buf);
  const auto third = s.find(' ', s.find(' ', s.find(' ') + 1) + 1);
  return s.substr(0, third) + " (1/5/15 min)";
}

int do_main(int argc, char** argv) {
  int baud = 1000000;
  double seconds = 3.0;
  double rate_hz = 200.0;
  double budget_us = 2000.0;
  int rt_priority = 0;
  CLI::App app{"hw_driver bench: bus time per cycle from bytes on the wire, and the sustained cycle rate "
               "against the virtual servo bus"};
  app.add_option("--baud", baud, "bus rate, bit/s");
  app.add_option("--seconds", seconds, "length of each virtual-bus run, s");
  app.add_option("--rate", rate_hz, "scheduled cycle rate and the rate target, Hz");
  app.add_option("--budget-us", budget_us, "bus-time budget of one cycle, us");
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority of the driver loop and the virtual bus thread (0 = normal)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!hw::SerialPort::supported_baud(baud)) {
    std::fprintf(stderr, "hw_driver_bench: unsupported baud %d\n", baud);
    return 2;
  }
  bool pass = true;
  auto us = [&](std::size_t bytes) { return fg::hw_driver::dxl::wire_time_us(bytes, baud); };

  // 1. Bus time from the packet format.
  const std::size_t n = hw::kNumMotors;
  const std::size_t goal_write = hw::sync_write_bytes(n, 4);
  const std::size_t read_instr = hw::sync_read_instruction_bytes(n);
  const std::size_t read_status = n * hw::status_bytes(hw::kPresentBlockLength);
  const std::size_t base = goal_write + read_instr + read_status;
  std::printf("bus time per cycle at %d bit/s (8N1, return delay 0):\n", baud);
  std::printf("  SyncWrite Goal Position, 4 servos            %4zu bytes %7.0f us\n", goal_write, us(goal_write));
  std::printf("  SyncRead instruction (126, 10 bytes)          %4zu bytes %7.0f us\n", read_instr, us(read_instr));
  std::printf("  4 status packets (current+velocity+position)  %4zu bytes %7.0f us\n", read_status, us(read_status));
  const bool base_ok = us(base) <= budget_us;
  std::printf("bus cycle (SyncWrite + SyncRead of 4 servos): %zu bytes = %.0f us of bus time (budget %.0f us): %s\n",
              base, us(base), budget_us, base_ok ? "OK" : "OVER");
  struct Opt {
    const char* name;
    std::size_t bytes;
  };
  const Opt opts[] = {{"torque enable SyncWrite", hw::sync_write_bytes(n, 1)},
                      {"goal current SyncWrite", hw::sync_write_bytes(n, 2)},
                      {"profile velocity SyncWrite", hw::sync_write_bytes(n, 4)},
                      {"hardware error Read", hw::read_transaction_bytes(1)},
                      {"housekeeping Read 64..70", hw::read_transaction_bytes(7)},
                      {"watchdog re-arm 2 x SyncWrite", 2 * hw::sync_write_bytes(n, 1)}};
  std::size_t worst = 0;
  const char* worst_name = "";
  for (const auto& o : opts) {
    std::printf("  optional: %-30s %4zu bytes %7.0f us\n", o.name, o.bytes, us(o.bytes));
    if (o.bytes > worst) {
      worst = o.bytes;
      worst_name = o.name;
    }
  }
  const bool worst_ok = us(base + worst) <= budget_us;
  std::printf("worst cycle (+ %s): %zu bytes = %.0f us of bus time (budget %.0f us): %s\n", worst_name, base + worst,
              us(base + worst), budget_us, worst_ok ? "OK" : "OVER");
  pass = pass && base_ok && worst_ok;

  // 2. The driver against the virtual bus.
  auto plant = std::make_shared<hw::FirstOrderPlant>(n);
  hw::VirtualBusOptions vo;
  vo.baud = baud;
  vo.rt_priority = rt_priority;
  if (rt_priority > 0) {
    std::string why;
    if (!fg::set_thread_realtime_priority(rt_priority, &why)) std::printf("note: %s; running with normal scheduling\n", why.c_str());
  }
  hw::VirtualServoBus vbus(vo, plant);
  hw::HwDriverConfig cfg;
  cfg.port = vbus.device_path();
  cfg.baud = baud;
  cfg.rate_hz = rate_hz;
  for (std::size_t m = 0; m < n; ++m) plant->set_position(m, fg::hw_driver::dxl::ticks_to_rad(cfg.motors[m].slack_offset_ticks));
  hw::SerialPort port(cfg.port, cfg.baud);
  hw::HandBus bus(port, 0.0, cfg.reply_timeout_margin_s);
  hw::HandDriver driver(bus, cfg);
  driver.start(Clock::now());
  driver.take_reports();

  const Figures free = run(driver, seconds, 0.0);
  std::printf("virtual bus, free-running: %.0f Hz sustained over %ld cycles (cycle mean %.0f us, p99 %.0f us, max %.0f us; "
              "%.1f bytes/cycle on the wire, max %.0f us of bus time; %lld bus errors)\n",
              free.rate_hz, free.cycles, free.mean_us, free.p99_us, free.max_us, free.bytes_per_cycle, free.max_bus_us,
              free.bus_errors);
  const Figures sched = run(driver, seconds, rate_hz);
  std::printf("machine load while measuring: %s; scheduling: %s\n", load_average().c_str(),
              rt_priority > 0 ? ("SCHED_FIFO " + std::to_string(rt_priority)).c_str() : "normal");
  std::printf("virtual bus, scheduled at %.0f Hz: %.1f Hz achieved over %ld cycles, %ld overruns (cycle mean %.0f us, "
              "p99 %.0f us, max %.0f us; %lld bus errors)\n",
              rate_hz, sched.rate_hz, sched.cycles, sched.overruns, sched.mean_us, sched.p99_us, sched.max_us,
              sched.bus_errors);
  const auto& c = driver.counters();
  std::printf("bus faults in both runs: %llu timeouts, %llu CRC, %llu wrong ID, %llu truncated, %llu malformed, "
              "%llu status errors, %llu noise\n",
              static_cast<unsigned long long>(c.timeouts), static_cast<unsigned long long>(c.crc_errors),
              static_cast<unsigned long long>(c.wrong_ids), static_cast<unsigned long long>(c.truncated),
              static_cast<unsigned long long>(c.malformed), static_cast<unsigned long long>(c.status_errors),
              static_cast<unsigned long long>(c.noise));
  for (const auto& r : driver.take_reports()) {
    if (r.find("timeout") != std::string::npos || r.find("noise") != std::string::npos) {
      std::printf("  e.g. %s\n", r.c_str());
      break;
    }
  }
  const bool rate_ok = free.rate_hz >= rate_hz && sched.rate_hz >= 0.99 * rate_hz;
  std::printf("sustained rate against the virtual bus: %.0f Hz free-running, %.1f Hz scheduled (target %.0f Hz): %s\n",
              free.rate_hz, sched.rate_hz, rate_hz, rate_ok ? "OK" : "BELOW");
  pass = pass && rate_ok;
  driver.stop();
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("hw_driver_bench", do_main, argc, argv, 1); }
