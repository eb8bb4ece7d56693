#include "fg/hw_driver/virtual_servo_bus.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "fg/hw_driver/dxl/status.hpp"
#include "fg/hw_driver/dxl/units.hpp"

namespace fg::hw_driver {
namespace x = dxl::xm430;
using dxl::Packet;

VirtualServoBus::VirtualServoBus(VirtualBusOptions options, std::shared_ptr<ServoPlant> plant)
    : options_(std::move(options)), plant_(std::move(plant)), t0_(std::chrono::steady_clock::now()), rng_(options_.seed) {
  if (!plant_ || plant_->num_motors() < options_.ids.size()) {
    throw std::invalid_argument("virtual bus: plant has fewer motors than servos");
  }
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_fd_ < 0 || ::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0) {
    const std::string e = std::strerror(errno);
    if (master_fd_ >= 0) ::close(master_fd_);
    throw std::runtime_error("virtual bus: cannot create a pseudo-terminal: " + e);
  }
  const char* name = ::ptsname(master_fd_);
  slave_path_ = name ? name : "";
  slave_fd_ = ::open(slave_path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave_fd_ < 0) {
    ::close(master_fd_);
    throw std::runtime_error("virtual bus: cannot open " + slave_path_);
  }
  termios tio{};
  ::tcgetattr(slave_fd_, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(slave_fd_, TCSANOW, &tio);
  ::fcntl(master_fd_, F_SETFL, ::fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
  ::fcntl(master_fd_, F_SETFD, FD_CLOEXEC);

  for (std::uint8_t id : options_.ids) {
    servos_.emplace_back(id);
    servos_.back().reboot_time_s = options_.reboot_time_s;
  }
  thread_ = std::thread([this] { run(); });
}

VirtualServoBus::~VirtualServoBus() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  ::close(slave_fd_);
  ::close(master_fd_);
}

double VirtualServoBus::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

double VirtualServoBus::wire_s(std::size_t bytes) const {
  return options_.emulate_wire_time ? dxl::wire_time_us(bytes, options_.baud) * 1e-6 : 0.0;
}

void VirtualServoBus::inject(std::uint8_t id, BusFault fault, int count, double late_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (int i = 0; i < count; ++i) faults_[id].items.emplace_back(fault, late_s);
}

void VirtualServoBus::raise_hardware_error(std::uint8_t id, std::uint8_t bits) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (VirtualServo* s = find(id)) s->raise_hardware_error(bits);
}

void VirtualServoBus::send_raw(const std::vector<std::uint8_t>& bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  out_.push_back(Pending{now_s(), bytes});
}

void VirtualServoBus::with_servo(std::uint8_t id, const std::function<void(VirtualServo&)>& fn) {
  std::lock_guard<std::mutex> lock(mutex_);
  VirtualServo* s = find(id);
  if (!s) throw std::invalid_argument("virtual bus: no servo " + std::to_string(id));
  fn(*s);
}

VirtualBusStats VirtualServoBus::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  VirtualBusStats s = stats_;
  s.parser = parser_.stats();
  return s;
}

VirtualServo* VirtualServoBus::find(std::uint8_t id) {
  for (auto& s : servos_) {
    if (s.id() == id) return &s;
  }
  return nullptr;
}

void VirtualServoBus::schedule_reply(VirtualServo& servo, const Packet& reply, double& t_s) {
  std::vector<std::uint8_t> bytes = dxl::encode(reply);
  double extra_delay = 0.0;
  auto& q = faults_[servo.id()].items;
  if (!q.empty()) {
    const auto [fault, late_s] = q.front();
    q.pop_front();
    ++stats_.faults_applied;
    switch (fault) {
      case BusFault::kCorruptCrc:
        bytes.back() ^= 0x5A;
        break;
      case BusFault::kDrop:
        return;
      case BusFault::kLate:
        extra_delay = late_s;
        break;
      case BusFault::kWrongId: {
        Packet p = reply;
        p.id = static_cast<std::uint8_t>((reply.id + 100) % 200);
        bytes = dxl::encode(p);
        break;
      }
      case BusFault::kTruncate:
        bytes.resize(bytes.size() / 2);
        break;
      case BusFault::kErrorByte: {
        Packet p = reply;
        p.params[0] = static_cast<std::uint8_t>((p.params[0] & 0x80) | dxl::status_error::kResultFail);
        bytes = dxl::encode(p);
        break;
      }
      case BusFault::kGarbage: {
        std::vector<std::uint8_t> g(1 + rng_() % 24);
        for (auto& b : g) b = static_cast<std::uint8_t>(rng_());
        bytes.insert(bytes.begin(), g.begin(), g.end());
        break;
      }
    }
  }
  const double return_delay = options_.emulate_wire_time
                                  ? servo.reg(x::kReturnDelayTime) * x::kSecondsPerReturnDelayUnit
                                  : 0.0;
  const double start = std::max(t_s, bus_free_s_) + return_delay;
  const double end = start + wire_s(bytes.size());
  t_s = end;
  if (extra_delay == 0.0) bus_free_s_ = end;
  ++stats_.replies;
  out_.push_back(Pending{end + extra_delay, std::move(bytes)});
}

void VirtualServoBus::on_packet(const Packet& p, double arrival_s) {
  namespace in_ = dxl::instruction;
  ++stats_.instructions;
  if (p.instruction == in_::kStatus) return;  // another device's reply (or an echo): not for us
  // Replies start once the instruction has left the wire.
  double t = arrival_s;
  if (p.instruction == in_::kSyncWrite || p.instruction == in_::kSyncRead) {
    if (p.id != dxl::kBroadcastId || p.params.size() < 4) return;
    const auto addr = static_cast<std::uint16_t>(dxl::get_le(&p.params[0], 2));
    const auto len = static_cast<std::uint16_t>(dxl::get_le(&p.params[2], 2));
    if (p.instruction == in_::kSyncWrite) {
      const std::size_t group = static_cast<std::size_t>(len) + 1;
      if (len == 0 || (p.params.size() - 4) % group != 0) return;  // malformed: the firmware ignores it
      for (std::size_t off = 4; off < p.params.size(); off += group) {
        if (VirtualServo* s = find(p.params[off])) s->sync_write(addr, &p.params[off + 1], len, arrival_s);
      }
      return;
    }
    for (std::size_t i = 4; i < p.params.size(); ++i) {
      VirtualServo* s = find(p.params[i]);
      if (!s) continue;
      if (auto r = s->sync_read(addr, len, arrival_s)) schedule_reply(*s, *r, t);
    }
    return;
  }
  if (p.id == dxl::kBroadcastId) {
    for (auto& s : servos_) {
      if (auto r = s.handle(p, arrival_s)) schedule_reply(s, *r, t);
    }
    return;
  }
  if (VirtualServo* s = find(p.id)) {
    if (auto r = s->handle(p, arrival_s)) schedule_reply(*s, *r, t);
  }
}

void VirtualServoBus::flush_due(double now) {
  // Replies leave in release order; a late reply does not hold back the ones behind it.
  std::stable_sort(out_.begin(), out_.end(), [](const Pending& a, const Pending& b) { return a.release_s < b.release_s; });
  while (!out_.empty() && out_.front().release_s <= now) {
    const auto& bytes = out_.front().bytes;
    const ssize_t w = ::write(master_fd_, bytes.data(), bytes.size());
    if (w > 0) stats_.bytes_out += static_cast<std::uint64_t>(w);
    if (w < static_cast<ssize_t>(bytes.size())) stats_.output_dropped += bytes.size() - static_cast<std::size_t>(std::max<ssize_t>(w, 0));
    out_.pop_front();
  }
}

void VirtualServoBus::step_plant(double now) {
  const double dt = now - last_step_s_;
  if (dt < options_.step_period_s) return;
  last_step_s_ = now;
  for (std::size_t i = 0; i < servos_.size(); ++i) servos_[i].push_drive(*plant_, i);
  plant_->advance(std::min(dt, 0.05));  // after a stall, do not jump
  for (std::size_t i = 0; i < servos_.size(); ++i) servos_[i].pull_state(*plant_, i, now);
}

void VirtualServoBus::run() {
  if (options_.rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = options_.rt_priority;
    const bool ok = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.rt_priority_set = ok;
  }
  std::array<std::uint8_t, 512> buf{};
  while (running_) {
    double wait_s = options_.step_period_s;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double now = now_s();
      for (const auto& o : out_) wait_s = std::min(wait_s, std::max(0.0, o.release_s - now));
    }
    timespec ts{0, static_cast<long>(wait_s * 1e9)};
    pollfd pfd{master_fd_, POLLIN, 0};
    ::ppoll(&pfd, 1, &ts, nullptr);
    std::lock_guard<std::mutex> lock(mutex_);
    for (;;) {
      const ssize_t r = ::read(master_fd_, buf.data(), buf.size());
      if (r <= 0) break;
      stats_.bytes_in += static_cast<std::uint64_t>(r);
      if (!silent_) parser_.feed(buf.data(), static_cast<std::size_t>(r));
    }
    const double now = now_s();
    if (silent_) {
      out_.clear();
      continue;
    }
    Packet p;
    while (parser_.next(p)) {
      // The instruction finished arriving one wire time after its first byte left the driver; the pty
      // delivers it at once, so account for its wire time here.
      const double arrival = now + wire_s(dxl::encode(p).size());
      bus_free_s_ = std::max(bus_free_s_, arrival);
      on_packet(p, arrival);
    }
    step_plant(now);
    flush_due(now);
  }
}

}  // namespace fg::hw_driver
