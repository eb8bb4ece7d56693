// A subscription that never lets bad input through or crash the process.
//
// Every datagram is decoded with the generated decoder inside a try block (exceptions never cross LCM's
// C callback), must decode to exactly the datagram's size (a wrong fingerprint, truncation or trailing
// bytes are rejected), and must pass the type's validator (finite values, ranges, enums, unit
// quaternions: see validate.hpp). Rejects are counted by reason and logged at a limited rate. The latest
// accepted message is kept with its receive time; an optional callback sees each accepted message.
//
// All message types of this project have fixed-size arrays only, so the generated decoders bound every
// read by the datagram size; see docs/ARCHITECTURE.md "Malformed input".
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>

#include "fg/common/bus.hpp"
#include "fg/common/log.hpp"
#include "fg/common/validate.hpp"

namespace fg {

struct SubscriberCounts {
  int64_t accepted = 0;
  int64_t rejected_decode = 0;   // decoder failed: wrong fingerprint, truncated, garbage
  int64_t rejected_size = 0;     // decoded size differs from the datagram size
  int64_t rejected_invalid = 0;  // decoded but failed validation
  int64_t rejected_handler = 0;  // the on_message callback threw
  int64_t rejected() const { return rejected_decode + rejected_size + rejected_invalid + rejected_handler; }
};

template <class Msg>
class SafeSubscriber {
 public:
  using Validator = std::function<bool(const Msg&, std::string* why)>;
  using Callback = std::function<void(const Msg&)>;

  // Subscribes to exactly `channel` (not a regex). The default validator is fg::validate(Msg).
  SafeSubscriber(Bus& bus, std::string_view channel,
                 Validator validator = [](const Msg& m, std::string* why) { return validate(m, why); })
      : bus_(bus), channel_(channel), validator_(std::move(validator)) {
    subscription_ = bus_.lcm().subscribe(channel_, &SafeSubscriber::handle, this);
  }
  ~SafeSubscriber() {
    if (subscription_ != nullptr) bus_.lcm().unsubscribe(subscription_);
  }
  SafeSubscriber(const SafeSubscriber&) = delete;
  SafeSubscriber& operator=(const SafeSubscriber&) = delete;

  void set_callback(Callback cb) { callback_ = std::move(cb); }

  bool has_message() const { return counts_.accepted > 0; }
  const Msg& latest() const { return latest_; }
  // Steady-clock time at which latest() was received.
  std::chrono::steady_clock::time_point latest_receive_time() const { return latest_time_; }
  // Counts accepted messages; a caller can compare with a stored value to see whether a new one came.
  int64_t accepted() const { return counts_.accepted; }
  // Returns true and copies the latest message if one arrived since the last take().
  bool take(Msg* out) {
    if (counts_.accepted == taken_) return false;
    taken_ = counts_.accepted;
    *out = latest_;
    return true;
  }
  const SubscriberCounts& counts() const { return counts_; }
  int64_t rejected() const { return counts_.rejected(); }
  const std::string& last_error() const { return last_error_; }
  const std::string& channel() const { return channel_; }

 private:
  void handle(const lcm::ReceiveBuffer* rbuf, const std::string& /*chan*/) {
    try {
      Msg m;
      const int64_t size = static_cast<int64_t>(rbuf->data_size);
      const int n = m.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size));
      if (n < 0) {
        ++counts_.rejected_decode;
        reject("cannot decode " + std::to_string(size) + " bytes as " + Msg::getTypeName() +
               " (wrong type, truncated or corrupt)");
        return;
      }
      if (n != size) {
        ++counts_.rejected_size;
        reject("decoded " + std::to_string(n) + " of " + std::to_string(size) + " bytes");
        return;
      }
      std::string why;
      if (!validator_(m, &why)) {
        ++counts_.rejected_invalid;
        reject("invalid " + std::string(Msg::getTypeName()) + ": " + why);
        return;
      }
      latest_ = m;
      latest_time_ = std::chrono::steady_clock::now();
      ++counts_.accepted;
      if (callback_) {
        try {
          callback_(latest_);
        } catch (const std::exception& e) {
          ++counts_.rejected_handler;
          reject(std::string("handler failed: ") + e.what());
        }
      }
    } catch (const std::exception& e) {
      ++counts_.rejected_decode;
      reject(std::string("decoder threw: ") + e.what());
    } catch (...) {
      ++counts_.rejected_decode;
      reject("decoder threw an unknown exception");
    }
  }

  void reject(std::string why) {
    last_error_ = std::move(why);
    const int64_t r = counts_.rejected();
    // First 10 rejects, then every 1000th: loud enough to notice, quiet under a flood.
    if (r <= 10 || r % 1000 == 0) {
      FG_LOG_WARN("%s: rejected message #%lld: %s", channel_.c_str(), static_cast<long long>(r),
                  last_error_.c_str());
    }
  }

  Bus& bus_;
  std::string channel_;
  Validator validator_;
  Callback callback_;
  lcm::Subscription* subscription_ = nullptr;
  Msg latest_{};
  std::chrono::steady_clock::time_point latest_time_{};
  SubscriberCounts counts_;
  int64_t taken_ = 0;
  std::string last_error_;
};

}  // namespace fg
