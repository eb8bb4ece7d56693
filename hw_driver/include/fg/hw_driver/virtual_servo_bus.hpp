// A virtual Dynamixel bus on a pseudo-terminal: simulated XM430 servos answer Protocol 2.0 on the pty's
// master side, so a driver opens device_path() exactly as it opens /dev/ttyUSB0. A background thread
// parses instructions, replies with the bus timing of the configured baud rate (wire time and Return Delay
// Time), steps a ServoPlant, and applies injected faults (corrupt CRC, dropped, late, wrong-ID, truncated
// or error-flagged replies, unsolicited garbage, hardware alerts).
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "fg/hw_driver/dxl/parser.hpp"
#include "fg/hw_driver/servo_plant.hpp"
#include "fg/hw_driver/virtual_servo.hpp"

namespace fg::hw_driver {

struct VirtualBusOptions {
  std::vector<std::uint8_t> ids{1, 2, 3, 4};  // servo i drives plant motor i
  int baud = 1000000;                          // bit/s used for wire-time emulation
  bool emulate_wire_time = true;               // delay replies by their bytes on the wire + return delay
  double step_period_s = 0.001;                // plant stepping period, s
  double reboot_time_s = 0.05;                 // servo unreachable after a Reboot, s
  std::uint64_t seed = 1;                      // for garbage bytes
  int rt_priority = 0;                         // SCHED_FIFO priority of the bus thread, 0 = normal scheduling
};

enum class BusFault {
  kCorruptCrc,  // reply with a flipped CRC byte
  kDrop,        // no reply
  kLate,        // reply after an extra delay
  kWrongId,     // reply claims another ID
  kTruncate,    // only the first half of the reply
  kErrorByte,   // status error number 1 (result fail) in the reply
  kGarbage,     // random bytes before the reply
};

struct VirtualBusStats {
  std::uint64_t instructions = 0;     // valid instruction packets received
  std::uint64_t replies = 0;          // status packets sent (including faulty ones)
  std::uint64_t faults_applied = 0;   // injected faults used up
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_out = 0;
  std::uint64_t output_dropped = 0;   // bytes the pty would not take
  dxl::ParserStats parser;            // of the instruction stream (CRC errors from the driver side)
  bool rt_priority_set = false;       // the requested SCHED_FIFO priority took effect
};

class VirtualServoBus {
 public:
  // `plant` must have at least options.ids.size() motors. Throws std::runtime_error if no pty.
  VirtualServoBus(VirtualBusOptions options, std::shared_ptr<ServoPlant> plant);
  ~VirtualServoBus();
  VirtualServoBus(const VirtualServoBus&) = delete;
  VirtualServoBus& operator=(const VirtualServoBus&) = delete;

  const std::string& device_path() const { return slave_path_; }

  // The next `count` replies of servo `id` get `fault`; kLate delays by `late_s`.
  void inject(std::uint8_t id, BusFault fault, int count = 1, double late_s = 0.02);
  void raise_hardware_error(std::uint8_t id, std::uint8_t bits);
  // Writes `bytes` onto the bus now, as noise or a hostile device would.
  void send_raw(const std::vector<std::uint8_t>& bytes);
  // Stops answering and stepping (a powered-off bus) while `frozen` is true.
  void set_silent(bool silent) { silent_ = silent; }

  // Runs `fn` on servo `id` under the bus lock (tests read and set registers this way).
  void with_servo(std::uint8_t id, const std::function<void(VirtualServo&)>& fn);
  VirtualBusStats stats() const;

 private:
  struct Pending {
    double release_s;
    std::vector<std::uint8_t> bytes;
  };
  struct FaultQueue {
    std::deque<std::pair<BusFault, double>> items;
  };

  double now_s() const;
  void run();
  void on_packet(const dxl::Packet& p, double arrival_s);
  void schedule_reply(VirtualServo& servo, const dxl::Packet& reply, double& t_s);
  void flush_due(double now);
  void step_plant(double now);
  VirtualServo* find(std::uint8_t id);
  double wire_s(std::size_t bytes) const;

  VirtualBusOptions options_;
  std::shared_ptr<ServoPlant> plant_;
  int master_fd_ = -1;
  int slave_fd_ = -1;  // held open so the pty survives driver reconnects and stays in raw mode
  std::string slave_path_;
  std::chrono::steady_clock::time_point t0_;

  mutable std::mutex mutex_;
  std::vector<VirtualServo> servos_;
  std::map<std::uint8_t, FaultQueue> faults_;
  std::deque<Pending> out_;
  dxl::PacketParser parser_{256};
  VirtualBusStats stats_;
  std::mt19937_64 rng_;
  double last_step_s_ = 0.0;
  double bus_free_s_ = 0.0;  // when the last scheduled reply ends on the wire
  std::atomic<bool> silent_{false};
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace fg::hw_driver
