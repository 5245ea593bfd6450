#include "maglev/rig_io/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace maglev::rig_io {

namespace {

speed_t speed_of(std::uint32_t baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 576000:
      return B576000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1152000:
      return B1152000;
    case 1500000:
      return B1500000;
    case 2000000:
      return B2000000;
    case 2500000:
      return B2500000;
    case 3000000:
      return B3000000;
    case 3500000:
      return B3500000;
    case 4000000:
      return B4000000;
    default:
      break;
  }
  throw std::invalid_argument("unsupported baud rate " + std::to_string(baud));
}

std::string open_advice(int error) {
  switch (error) {
    case ENOENT:
      return " (is the rig plugged in? `ls /dev/ttyACM*`; for a rehearsal start "
             "maglev-rig-emulator)";
    case EACCES:
      return " (add yourself to the dialout group: `sudo usermod -aG dialout $USER`, then log in "
             "again; or install a udev rule, README \"Attaching the rig\")";
    case EBUSY:
      return " (another program holds the rig: a second bridge, a serial monitor?)";
    default:
      return "";
  }
}

}  // namespace

SerialPort::SerialPort(const std::string& path, std::uint32_t baud) : path_(path) {
  const speed_t speed = speed_of(baud);
  // O_NONBLOCK only for the open itself: a modem line without carrier would block it.
  fd_ = FileDescriptor(::open(path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK));
  if (!fd_.valid()) {
    const int error = errno;
    throw std::runtime_error("cannot open " + path + ": " + std::strerror(error) +
                             open_advice(error));
  }
  if (::ioctl(fd_.get(), TIOCEXCL) != 0 && errno != ENOTTY)
    throw std::runtime_error("cannot get exclusive use of " + path + ": " + std::strerror(errno));
  termios tio{};
  if (::tcgetattr(fd_.get(), &tio) != 0)
    throw std::runtime_error(path + " is not a serial device: " + std::strerror(errno));
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;  // no modem control, receiver on
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;  // read returns what is there; poll() does the waiting
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd_.get(), TCSANOW, &tio) != 0)
    throw std::runtime_error("cannot set raw mode on " + path + ": " + std::strerror(errno));
  // The descriptor stays non-blocking: write_all() waits in poll() with a deadline instead.
}

void SerialPort::write_all(std::span<const std::uint8_t> bytes,
                           std::chrono::nanoseconds timeout) const {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_.get(), bytes.data() + done, bytes.size() - done);
    if (n >= 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN)
      throw std::runtime_error("write to " + path_ + " failed: " + std::strerror(errno));
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
    pollfd fd{fd_.get(), POLLOUT, 0};
    const int ready = left.count() > 0 ? ::poll(&fd, 1, static_cast<int>(left.count())) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0)
      throw SerialWriteTimeout(
          "write to " + path_ + " did not complete within " +
          std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()) +
          " ms (" + std::to_string(done) + " of " + std::to_string(bytes.size()) +
          " bytes written): the rig stopped reading its serial line");
    if (ready < 0)
      throw std::runtime_error("poll on " + path_ + " failed: " + std::strerror(errno));
    if ((fd.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0 && (fd.revents & POLLOUT) == 0)
      throw std::runtime_error("write to " + path_ +
                               " failed: the device hung up (the rig was unplugged or the "
                               "emulator stopped)");
  }
}

void SerialPort::write_noexcept(std::span<const std::uint8_t> bytes) const noexcept {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

std::size_t SerialPort::read_some(std::span<std::uint8_t> buffer) const {
  for (;;) {
    const ssize_t n = ::read(fd_.get(), buffer.data(), buffer.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EINTR) continue;
    if (errno == EAGAIN) return 0;
    throw std::runtime_error(
        "read from " + path_ + " failed: " + std::strerror(errno) +
        (errno == EIO ? " (the rig was unplugged or the emulator stopped)" : ""));
  }
}

void SerialPort::flush_input() const {
  ::tcflush(fd_.get(), TCIFLUSH);
}

}  // namespace maglev::rig_io
