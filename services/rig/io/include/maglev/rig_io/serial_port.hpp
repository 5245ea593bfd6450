#pragma once
// The rig's USB serial device in raw mode: 8N1, no flow control, no echo, no line
// discipline (a byte is a byte), exclusive (TIOCEXCL: a second bridge cannot open the rig).
// Reads return what has arrived; writes are complete within a bound or throw: the descriptor is
// non-blocking, so a rig that stops draining its line (USB buffer full, firmware hung) costs a
// writer at most that bound, never a hang (issue 12, row 9).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "maglev/rig_io/file_descriptor.hpp"

namespace maglev::rig_io {

class SerialWriteTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SerialPort {
 public:
  // Throws std::runtime_error with what to check (missing device, permission: dialout).
  SerialPort(const std::string& path, std::uint32_t baud);

  int fd() const { return fd_.get(); }
  const std::string& path() const { return path_; }
  // Writes every byte (retrying on EINTR and short writes, waiting in poll() while the line is
  // full) within `timeout`; throws SerialWriteTimeout when the rig did not take them by then, and
  // std::runtime_error on any other error. Both name the device.
  void write_all(std::span<const std::uint8_t> bytes, std::chrono::nanoseconds timeout) const;
  // Best effort, async-signal-safe, never waits: for the exit paths.
  void write_noexcept(std::span<const std::uint8_t> bytes) const noexcept;
  // Reads what is there (0 when nothing); throws when the device went away.
  std::size_t read_some(std::span<std::uint8_t> buffer) const;
  // Discards what the kernel has buffered from the device (stale records).
  void flush_input() const;

 private:
  std::string path_;
  FileDescriptor fd_;
};

}  // namespace maglev::rig_io
