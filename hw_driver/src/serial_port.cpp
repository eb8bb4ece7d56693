#include "fg/hw_driver/serial_port.hpp"

#include <fcntl.h>
#include <linux/serial.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace fg::hw_driver {
namespace {

struct BaudMap {
  int bps;
  speed_t code;
};
constexpr std::array<BaudMap, 10> kBauds = {{{9600, B9600},
                                             {57600, B57600},
                                             {115200, B115200},
                                             {230400, B230400},
                                             {460800, B460800},
                                             {1000000, B1000000},
                                             {2000000, B2000000},
                                             {3000000, B3000000},
                                             {3500000, B3500000},
                                             {4000000, B4000000}}};

int remaining_ms(std::chrono::steady_clock::time_point deadline) {
  const auto left = deadline - std::chrono::steady_clock::now();
  if (left <= std::chrono::steady_clock::duration::zero()) return 0;
  // Round up so a 300 us budget still waits rather than spinning.
  return static_cast<int>(std::chrono::duration_cast<std::chrono::microseconds>(left).count() / 1000 + 1);
}

std::string errno_text(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

bool SerialPort::supported_baud(int baud) {
  for (const auto& b : kBauds) {
    if (b.bps == baud) return true;
  }
  return false;
}

SerialPort::SerialPort(const std::string& path, int baud, std::string* warning) : path_(path), baud_(baud) {
  speed_t code = 0;
  bool found = false;
  for (const auto& b : kBauds) {
    if (b.bps == baud) {
      code = b.code;
      found = true;
    }
  }
  if (!found) throw std::runtime_error("serial " + path + ": unsupported baud rate " + std::to_string(baud));

  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(errno_text("serial " + path + ": open"));

  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    const std::string e = errno_text("serial " + path + ": not a terminal (tcgetattr)");
    ::close(fd_);
    throw std::runtime_error(e);
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, code);
  ::cfsetospeed(&tio, code);
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const std::string e = errno_text("serial " + path + ": tcsetattr");
    ::close(fd_);
    throw std::runtime_error(e);
  }
  ::tcflush(fd_, TCIOFLUSH);

  // ASYNC_LOW_LATENCY makes ftdi_sio use a 1 ms latency timer; a pty has no serial_struct and says no.
  serial_struct ss{};
  if (::ioctl(fd_, TIOCGSERIAL, &ss) == 0) {
    ss.flags |= ASYNC_LOW_LATENCY;
    if (::ioctl(fd_, TIOCSSERIAL, &ss) != 0 && warning) *warning = errno_text("low-latency flag not set");
  } else if (warning) {
    *warning = "low-latency flag not available on " + path + " (not a USB/serial UART; fine for a pty)";
  }
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialPort::write_all(const std::uint8_t* data, std::size_t n, std::chrono::steady_clock::time_point deadline) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR) {
      last_error_ = errno_text("write");
      return false;
    }
    const int ms = remaining_ms(deadline);
    if (ms == 0) {
      last_error_ = "write timed out";
      return false;
    }
    pollfd pfd{fd_, POLLOUT, 0};
    ::poll(&pfd, 1, ms);
  }
  return true;
}

long SerialPort::read_some(std::uint8_t* data, std::size_t capacity, std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    const ssize_t r = ::read(fd_, data, capacity);
    if (r > 0) return static_cast<long>(r);
    if (r < 0 && errno != EAGAIN && errno != EINTR) {
      last_error_ = errno_text("read");
      return -1;
    }
    const int ms = remaining_ms(deadline);
    if (ms == 0) return 0;
    pollfd pfd{fd_, POLLIN, 0};
    const int pr = ::poll(&pfd, 1, ms);
    if (pr > 0 && (pfd.revents & (POLLERR | POLLNVAL))) {
      last_error_ = "device error (poll)";
      return -1;
    }
  }
}

std::size_t SerialPort::drain_input() {
  std::size_t total = 0;
  std::array<std::uint8_t, 256> tmp{};
  for (;;) {
    const ssize_t r = ::read(fd_, tmp.data(), tmp.size());
    if (r <= 0) break;
    total += static_cast<std::size_t>(r);
  }
  return total;
}

}  // namespace fg::hw_driver
