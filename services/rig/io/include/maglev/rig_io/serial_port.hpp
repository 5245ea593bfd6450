#pragma once
// The rig's USB serial device in raw mode: 8N1, no flow control, no echo, no line
// discipline (a byte is a byte), exclusive (TIOCEXCL: a second bridge cannot open the rig).
// Reads return what has arrived; writes are complete or throw.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "maglev/rig_io/file_descriptor.hpp"

namespace maglev::rig_io {

class SerialPort {
 public:
  // Throws std::runtime_error with what to check (missing device, permission: dialout).
  SerialPort(const std::string& path, std::uint32_t baud);

  int fd() const { return fd_.get(); }
  const std::string& path() const { return path_; }
  // Writes every byte (retrying on EINTR and short writes); throws on error.
  void write_all(std::span<const std::uint8_t> bytes) const;
  // Best effort, async-signal-safe: for the exit paths.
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
