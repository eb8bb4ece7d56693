// A raw serial port on Linux termios: 8N1, no flow control, non-blocking reads with a deadline, and the
// kernel's low-latency flag where the driver supports it (FTDI). Works on a pseudo-terminal too, which is
// how the tests reach the virtual servo bus through a real file descriptor.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace fg::hw_driver {

class SerialPort {
 public:
  // Opens and configures `path` at `baud` bit/s. Throws std::runtime_error with the reason (no such
  // device, permission, unsupported baud). `warning` receives a note when low latency could not be set.
  SerialPort(const std::string& path, int baud, std::string* warning = nullptr);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Writes all bytes, waiting at most until `deadline`; false on timeout or error (see last_error()).
  bool write_all(const std::uint8_t* data, std::size_t n, std::chrono::steady_clock::time_point deadline);
  // Reads what is available, waiting until `deadline` for the first byte; returns bytes read (0 on
  // timeout), -1 on an error such as the device going away.
  long read_some(std::uint8_t* data, std::size_t capacity, std::chrono::steady_clock::time_point deadline);
  // Discards and returns the count of bytes already waiting (late replies from an earlier transaction).
  std::size_t drain_input();

  int baud() const { return baud_; }
  const std::string& path() const { return path_; }
  const std::string& last_error() const { return last_error_; }
  int fd() const { return fd_; }

  // True if `baud` is one of the rates termios can set here.
  static bool supported_baud(int baud);

 private:
  std::string path_;
  int baud_ = 0;
  int fd_ = -1;
  std::string last_error_;
};

}  // namespace fg::hw_driver
