#include "fg/hw_driver/hand_bus.hpp"

#include <algorithm>
#include <array>

#include "fg/hw_driver/dxl/status.hpp"
#include "fg/hw_driver/dxl/units.hpp"

namespace fg::hw_driver {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

// Status packets the driver expects are small; a LEN beyond this is garbage, rejected at once.
constexpr std::size_t kMaxReplyLengthField = 64;

}  // namespace

const char* fault_kind_name(FaultKind k) {
  switch (k) {
    case FaultKind::kTimeout: return "timeout";
    case FaultKind::kCrc: return "CRC error";
    case FaultKind::kWrongId: return "wrong ID";
    case FaultKind::kTruncated: return "truncated reply";
    case FaultKind::kMalformed: return "malformed reply";
    case FaultKind::kStatusError: return "status error";
    case FaultKind::kAlert: return "hardware alert";
    case FaultKind::kNoise: return "noise bytes";
    case FaultKind::kWriteFailed: return "write failed";
  }
  return "?";
}

bool decode_present_block(const std::vector<std::uint8_t>& data, PresentSample& out) {
  if (data.size() != kPresentBlockLength) return false;
  out.current_raw = static_cast<std::int16_t>(dxl::get_le_signed(&data[0], 2));
  out.velocity_raw = dxl::get_le_signed(&data[2], 4);
  out.position_ticks = dxl::get_le_signed(&data[6], 4);
  return true;
}

std::size_t sync_write_bytes(std::size_t servos, std::size_t data_len) { return 14 + servos * (1 + data_len); }
std::size_t sync_read_instruction_bytes(std::size_t servos) { return 14 + servos; }
std::size_t status_bytes(std::size_t data_len) { return 11 + data_len; }
std::size_t read_transaction_bytes(std::size_t data_len) { return 14 + status_bytes(data_len); }
std::size_t write_transaction_bytes(std::size_t data_len) { return 12 + data_len + status_bytes(0); }

HandBus::HandBus(SerialPort& port, double return_delay_s, double margin_s)
    : port_(port), return_delay_s_(return_delay_s), margin_s_(margin_s), parser_(kMaxReplyLengthField) {}

void HandBus::record(FaultKind kind, int id, std::string detail) {
  switch (kind) {
    case FaultKind::kTimeout: ++counters_.timeouts; break;
    case FaultKind::kCrc: ++counters_.crc_errors; break;
    case FaultKind::kWrongId: ++counters_.wrong_ids; break;
    case FaultKind::kTruncated: ++counters_.truncated; break;
    case FaultKind::kMalformed: ++counters_.malformed; break;
    case FaultKind::kStatusError: ++counters_.status_errors; break;
    case FaultKind::kAlert: ++counters_.alerts; break;
    case FaultKind::kNoise: ++counters_.noise; break;
    case FaultKind::kWriteFailed: ++counters_.write_failures; break;
  }
  // Bounded: a storm of faults keeps the first ones (the cause) and drops the rest from the log only.
  if (events_.size() < 64) events_.push_back(FaultEvent{kind, id, std::move(detail)});
}

std::vector<FaultEvent> HandBus::take_events() {
  std::vector<FaultEvent> e;
  e.swap(events_);
  return e;
}

std::size_t HandBus::take_wire_bytes() {
  const std::size_t b = wire_bytes_;
  wire_bytes_ = 0;
  return b;
}

std::vector<Reply> HandBus::exchange(const dxl::Packet& instr, const std::vector<std::uint8_t>& ids,
                                     int reply_data_len, const char* what) {
  std::vector<Reply> replies(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) replies[i].id = ids[i];

  // Bytes waiting before we speak are late replies of an earlier transaction or noise.
  const std::size_t stray = port_.drain_input();
  if (stray > 0) {
    record(FaultKind::kNoise, -1, std::to_string(stray) + " stray bytes before " + what);
    wire_bytes_ += stray;
  }
  parser_.reset();
  const dxl::ParserStats before = parser_.stats();

  tx_.clear();
  dxl::encode(instr, tx_);
  const int baud = port_.baud();
  const auto start = Clock::now();
  double expect_s = dxl::wire_time_us(tx_.size(), baud) * 1e-6;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::size_t len = reply_data_len >= 0 ? static_cast<std::size_t>(reply_data_len) : 16;
    expect_s += return_delay_s_ + dxl::wire_time_us(status_bytes(len), baud) * 1e-6;
  }
  const auto deadline = start + seconds(expect_s + margin_s_);
  if (!port_.write_all(tx_.data(), tx_.size(), deadline)) {
    record(FaultKind::kWriteFailed, ids.size() == 1 ? ids[0] : -1, std::string(what) + ": " + port_.last_error());
    return replies;
  }
  wire_bytes_ += tx_.size();
  if (ids.empty()) return replies;

  std::vector<bool> done(ids.size(), false);
  std::size_t remaining = ids.size();
  int wrong_id_unattributed = 0;
  std::array<std::uint8_t, 256> buf{};
  dxl::Packet p;
  dxl::StatusReply st;
  while (remaining > 0) {
    const long n = port_.read_some(buf.data(), buf.size(), deadline);
    if (n < 0) {
      record(FaultKind::kWriteFailed, -1, std::string(what) + ": " + port_.last_error());
      break;
    }
    if (n == 0) break;  // deadline
    wire_bytes_ += static_cast<std::size_t>(n);
    parser_.feed(buf.data(), static_cast<std::size_t>(n));
    while (remaining > 0 && parser_.next(p)) {
      if (!dxl::decode_status(p, st)) {
        record(FaultKind::kMalformed, p.id, std::string(what) + ": not a status packet (instruction " +
                                                std::to_string(p.instruction) + ")");
        continue;
      }
      bool asked = false;
      std::size_t k = ids.size();
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] != st.id) continue;
        asked = true;
        if (!done[i]) k = i;
      }
      const bool known = std::find(known_ids_.begin(), known_ids_.end(), st.id) != known_ids_.end();
      if (!asked && known) {
        record(FaultKind::kNoise, st.id, std::string(what) + ": late reply (not asked in this transaction)");
        continue;
      }
      if (!asked) {
        ++wrong_id_unattributed;
        record(FaultKind::kWrongId, st.id, std::string(what) + ": unexpected reply from ID " + std::to_string(st.id));
        continue;
      }
      const bool length_ok = reply_data_len < 0 || st.data.size() == static_cast<std::size_t>(reply_data_len);
      if (k == ids.size() || (st.error_number == 0 && !length_ok)) {
        // A servo we asked, but a second reply or one of another length: a late reply to an earlier
        // transaction. Not this transaction's answer; keep waiting for that.
        record(FaultKind::kNoise, st.id, std::string(what) + ": late or duplicate reply (" + std::to_string(st.data.size()) +
                                             " data bytes)");
        continue;
      }
      done[k] = true;
      --remaining;
      Reply& r = replies[k];
      r.alert = st.alert;
      if (st.alert) record(FaultKind::kAlert, st.id, std::string(what) + ": hardware alert bit");
      if (st.error_number != 0) {
        record(FaultKind::kStatusError, st.id, std::string(what) + ": " + dxl::status_error_name(st.error_number));
        continue;
      }
      r.ok = true;
      r.data = st.data;
    }
  }

  // Attribute the missing replies: CRC errors and wrong IDs seen explain them first (one event each).
  const dxl::ParserStats& after = parser_.stats();
  std::uint64_t crc_unattributed = after.crc_errors - before.crc_errors;
  const std::uint64_t malformed_frames =
      (after.bad_headers - before.bad_headers) + (after.bad_stuffing - before.bad_stuffing);
  const int pending = parser_.pending_id();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (done[i]) continue;
    const std::string ctx = std::string(what) + " reply";
    if (crc_unattributed > 0) {
      --crc_unattributed;
      record(FaultKind::kCrc, ids[i], ctx);
    } else if (pending == ids[i]) {
      record(FaultKind::kTruncated, ids[i], ctx + " (" + std::to_string(parser_.buffered()) + " bytes)");
    } else if (wrong_id_unattributed > 0) {
      --wrong_id_unattributed;  // already counted as a wrong-ID event
    } else if (!quiet_timeouts_) {
      record(FaultKind::kTimeout, ids[i], ctx);
    }
  }
  for (std::uint64_t i = 0; i < crc_unattributed; ++i) record(FaultKind::kCrc, -1, std::string(what) + ": extra frame");
  if (malformed_frames > 0) record(FaultKind::kMalformed, -1, std::string(what) + ": " + std::to_string(malformed_frames) + " bad headers");
  // Garbage that was not part of a CRC-failed frame (those discard their bytes one by one as well).
  const std::uint64_t discarded = after.bytes_discarded - before.bytes_discarded;
  if (discarded > 0 && after.crc_errors == before.crc_errors && malformed_frames == 0) {
    record(FaultKind::kNoise, -1, std::string(what) + ": " + std::to_string(discarded) + " bytes outside packets");
  }
  parser_.reset();
  return replies;
}

Reply HandBus::ping(std::uint8_t id) { return exchange(dxl::make_ping(id), {id}, 3, "ping").front(); }

Reply HandBus::read(std::uint8_t id, std::uint16_t address, std::uint16_t length) {
  return exchange(dxl::make_read(id, address, length), {id}, length, "read").front();
}

Reply HandBus::write(std::uint8_t id, const dxl::Register& reg, std::int64_t value) {
  return exchange(dxl::make_write_value(id, reg.address, static_cast<std::uint32_t>(value), reg.size), {id}, 0,
                  "write").front();
}

Reply HandBus::reboot(std::uint8_t id) { return exchange(dxl::make_reboot(id), {id}, 0, "reboot").front(); }

Reply HandBus::probe(std::uint8_t id) {
  quiet_timeouts_ = true;
  Reply r = exchange(dxl::make_ping(id), {id}, 3, "ping").front();
  quiet_timeouts_ = false;
  return r;
}

bool HandBus::sync_write(const dxl::Register& reg, const std::vector<std::pair<std::uint8_t, std::int64_t>>& values) {
  std::vector<std::pair<std::uint8_t, std::vector<std::uint8_t>>> items;
  items.reserve(values.size());
  for (const auto& [id, v] : values) {
    std::vector<std::uint8_t> d;
    dxl::put_le(d, static_cast<std::uint32_t>(v), reg.size);
    items.emplace_back(id, std::move(d));
  }
  const std::uint64_t failures = counters_.write_failures;
  exchange(dxl::make_sync_write(reg.address, reg.size, items), {}, 0, "sync write");
  return counters_.write_failures == failures;
}

std::vector<Reply> HandBus::sync_read(std::uint16_t address, std::uint16_t length, const std::vector<std::uint8_t>& ids) {
  return exchange(dxl::make_sync_read(address, length, ids), ids, length, "sync read");
}

}  // namespace fg::hw_driver
