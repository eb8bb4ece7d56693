// Transactions on a Dynamixel bus of a few servos, over a SerialPort: unicast ping/read/write/reboot with
// status, SyncWrite (no status) and SyncRead of the present current/velocity/position block. Every reply
// is checked (CRC, ID, instruction, length, error byte), and each problem becomes one counted FaultEvent:
// a missing reply is blamed on a CRC error or a wrong-ID reply seen in the same transaction if there was
// one, on a truncated reply if its header arrived, else it is a timeout. A reply from a servo of this bus
// that was not asked, came twice or has another length is a late reply of an earlier transaction: noise,
// not this transaction's answer. Never blocks past a deadline computed from the bytes on the wire plus a
// margin.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "fg/hw_driver/dxl/control_table.hpp"
#include "fg/hw_driver/dxl/parser.hpp"
#include "fg/hw_driver/serial_port.hpp"

namespace fg::hw_driver {

enum class FaultKind : std::uint8_t {
  kTimeout,      // no reply by the deadline
  kCrc,          // a reply whose CRC did not match
  kWrongId,      // a reply from an ID that was not asked (or twice)
  kTruncated,    // the start of a reply, never its end
  kMalformed,    // wrong length, not a status packet, bad stuffing
  kStatusError,  // the servo answered with an error number (result fail, range, access...)
  kAlert,        // hardware alert bit in a status packet
  kNoise,        // bytes on the bus that were not part of any packet
  kWriteFailed,  // the port did not take the instruction
};
const char* fault_kind_name(FaultKind k);

struct FaultEvent {
  FaultKind kind;
  int servo_id;         // -1 when it cannot be attributed to one servo
  std::string detail;   // e.g. "sync read 126+10", "data range error", "7 bytes"
};

struct FaultCounters {
  std::uint64_t timeouts = 0, crc_errors = 0, wrong_ids = 0, truncated = 0, malformed = 0, status_errors = 0,
                alerts = 0, noise = 0, write_failures = 0;
  // What hand_status_t.bus_errors counts: every bus-level fault (alerts are hardware, counted apart).
  std::uint64_t bus_errors() const {
    return timeouts + crc_errors + wrong_ids + truncated + malformed + status_errors + noise + write_failures;
  }
};

// One servo's reply in a transaction.
struct Reply {
  std::uint8_t id = 0;
  bool ok = false;     // a well-formed status with error number 0
  bool alert = false;  // hardware alert bit
  std::vector<std::uint8_t> data;
};

// Present block read each cycle: Present Current (126, 2) + Present Velocity (128, 4) + Present Position
// (132, 4), contiguous, so one SyncRead gets all three.
constexpr std::uint16_t kPresentBlockAddress = dxl::xm430::kPresentCurrent.address;
constexpr std::uint16_t kPresentBlockLength = 10;
struct PresentSample {
  std::int16_t current_raw = 0;
  std::int32_t velocity_raw = 0;
  std::int32_t position_ticks = 0;
};
bool decode_present_block(const std::vector<std::uint8_t>& data, PresentSample& out);

class HandBus {
 public:
  // `return_delay_s`: the servos' Return Delay Time; `margin_s`: slack added to every reply deadline.
  HandBus(SerialPort& port, double return_delay_s, double margin_s);

  // Unicast transactions; each returns the servo's reply (ok=false on any fault, recorded as an event).
  Reply ping(std::uint8_t id);
  Reply read(std::uint8_t id, std::uint16_t address, std::uint16_t length);
  Reply write(std::uint8_t id, const dxl::Register& reg, std::int64_t value);
  Reply reboot(std::uint8_t id);
  // A ping whose missing reply is expected (a servo still rebooting): a timeout is not a fault.
  Reply probe(std::uint8_t id);
  // Broadcast, no reply. `values` pairs servo ID and raw value. False if the port failed.
  bool sync_write(const dxl::Register& reg, const std::vector<std::pair<std::uint8_t, std::int64_t>>& values);
  // SyncRead of `length` bytes at `address`; one Reply per asked ID, in the order asked.
  std::vector<Reply> sync_read(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids);

  // Faults of the most recent transactions since the last take_events().
  std::vector<FaultEvent> take_events();
  const FaultCounters& counters() const { return counters_; }
  // Bytes written and read since the last call (for bus time per cycle).
  std::size_t take_wire_bytes();
  // The IDs on this bus: a reply from one of them that was not asked is a late reply (noise), from any
  // other ID it is a wrong-ID fault. Empty: every unasked ID is a wrong ID.
  void set_known_ids(std::vector<std::uint8_t> ids) { known_ids_ = std::move(ids); }
  void set_return_delay(double s) { return_delay_s_ = s; }
  void set_margin(double s) { margin_s_ = s; }
  double margin() const { return margin_s_; }
  const dxl::ParserStats& parser_stats() const { return parser_.stats(); }

 private:
  // Sends `instr`; collects status replies of `ids` (each `reply_data_len` data bytes, or any if < 0).
  std::vector<Reply> exchange(const dxl::Packet& instr, const std::vector<std::uint8_t>& ids, int reply_data_len,
                              const char* what);
  void record(FaultKind kind, int id, std::string detail);

  SerialPort& port_;
  double return_delay_s_;
  double margin_s_;
  dxl::PacketParser parser_;
  std::vector<std::uint8_t> tx_;
  FaultCounters counters_;
  std::vector<FaultEvent> events_;
  std::size_t wire_bytes_ = 0;
  bool quiet_timeouts_ = false;
  std::vector<std::uint8_t> known_ids_;
};

// Bytes on the wire of the standard transactions, for the bus-time budget (pure arithmetic on the
// packet format; the tests check them against real encoded packets).
std::size_t sync_write_bytes(std::size_t servos, std::size_t data_len);
std::size_t sync_read_instruction_bytes(std::size_t servos);
std::size_t status_bytes(std::size_t data_len);
std::size_t read_transaction_bytes(std::size_t data_len);   // Read instruction + one status
std::size_t write_transaction_bytes(std::size_t data_len);  // Write instruction + one status

}  // namespace fg::hw_driver
