// virtual_servo_bus: four simulated XM430 servos (first-order plant) on a pseudo-terminal, so hw_driver
// can be tried without hardware: `virtual_servo_bus --link ./fake_hand` then
// `hw_driver --port ./fake_hand`. Prints the pty's path; runs until SIGINT/SIGTERM.
// Exit codes: 0 clean stop, 1 no pty or the link could not be made, 2 bad flags.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <thread>
#include <unistd.h>

#include "fg/common/main_guard.hpp"
#include "fg/hw_driver/dxl/units.hpp"
#include "fg/hw_driver/virtual_servo_bus.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int do_main(int argc, char** argv) {
  std::vector<int> ids{1, 2, 3, 4};
  std::string link;
  int baud = 1000000;
  bool no_wire_time = false;
  int start_ticks = 2048;
  CLI::App app{"Simulated XM430 servos on a pty for hw_driver (Protocol 2.0, control table, watchdog)"};
  app.add_option("--ids", ids, "servo IDs (motor order)")->delimiter(',');
  app.add_option("--link", link, "also make a symlink with this path to the pty");
  app.add_option("--baud", baud, "bus rate the reply timing emulates, bit/s");
  app.add_flag("--no-wire-time", no_wire_time, "reply at once instead of after the bytes' wire time");
  app.add_option("--start-ticks", start_ticks, "initial shaft position of every servo, ticks");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  fg::hw_driver::VirtualBusOptions o;
  o.ids.clear();
  for (int id : ids) {
    if (id < 0 || id > 252) {
      std::fprintf(stderr, "virtual_servo_bus: ID %d not in 0..252\n", id);
      return 2;
    }
    o.ids.push_back(static_cast<std::uint8_t>(id));
  }
  o.baud = baud;
  o.emulate_wire_time = !no_wire_time;
  auto plant = std::make_shared<fg::hw_driver::FirstOrderPlant>(o.ids.size());
  for (std::size_t m = 0; m < o.ids.size(); ++m) plant->set_position(m, fg::hw_driver::dxl::ticks_to_rad(start_ticks));
  fg::hw_driver::VirtualServoBus bus(o, plant);
  if (!link.empty()) {
    ::unlink(link.c_str());
    if (::symlink(bus.device_path().c_str(), link.c_str()) != 0) {
      std::perror(("virtual_servo_bus: symlink " + link).c_str());
      return 1;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::printf("virtual servo bus on %s%s%s (%zu servos)\n", bus.device_path().c_str(), link.empty() ? "" : " -> ",
              link.c_str(), o.ids.size());
  std::fflush(stdout);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto s = bus.stats();
  std::printf("virtual servo bus: %llu instructions, %llu replies, %llu CRC errors in instructions\n",
              static_cast<unsigned long long>(s.instructions), static_cast<unsigned long long>(s.replies),
              static_cast<unsigned long long>(s.parser.crc_errors));
  if (!link.empty()) ::unlink(link.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("virtual_servo_bus", do_main, argc, argv, 1); }
