#pragma once
// A POSIX file descriptor owned by one object: closed when it goes, movable, not copyable.

#include <utility>

namespace maglev::rig_io {

class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() { reset(); }
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  FileDescriptor& operator=(FileDescriptor&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  void reset();

 private:
  int fd_ = -1;
};

// A pipe whose write end wakes a thread blocked in poll() on its read end.
class WakePipe {
 public:
  WakePipe();
  int read_fd() const { return read_.get(); }
  void wake() const;  // async-signal-safe
  void drain() const;

 private:
  FileDescriptor read_;
  FileDescriptor write_;
};

}  // namespace maglev::rig_io
