#include "maglev/rig_io/file_descriptor.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace maglev::rig_io {

void FileDescriptor::reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

WakePipe::WakePipe() {
  std::array<int, 2> fds{};
  if (::pipe2(fds.data(), O_CLOEXEC | O_NONBLOCK) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  read_ = FileDescriptor(fds[0]);
  write_ = FileDescriptor(fds[1]);
}

void WakePipe::wake() const {
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(write_.get(), &byte, 1);
}

void WakePipe::drain() const {
  std::array<char, 64> bytes{};
  while (::read(read_.get(), bytes.data(), bytes.size()) > 0) {
  }
}

}  // namespace maglev::rig_io
