#include "maglev/rig_io/pseudo_terminal.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace maglev::rig_io {

PseudoTerminal open_pseudo_terminal() {
  int master = -1;
  int slave = -1;
  termios raw{};
  ::cfmakeraw(&raw);  // no echo, no CR/LF translation: the bytes of the protocol pass untouched
  std::array<char, 256> name{};
  if (::openpty(&master, &slave, name.data(), &raw, nullptr) != 0)
    throw std::runtime_error(std::string("openpty: ") + std::strerror(errno));
  PseudoTerminal pty{FileDescriptor(master), FileDescriptor(slave), std::string(name.data())};
  const int flags = ::fcntl(master, F_GETFL);
  if (flags < 0 || ::fcntl(master, F_SETFL, flags | O_NONBLOCK) != 0 ||
      ::fcntl(master, F_SETFD, FD_CLOEXEC) != 0 || ::fcntl(slave, F_SETFD, FD_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pseudo-terminal set-up: ") + std::strerror(errno));
  return pty;
}

}  // namespace maglev::rig_io
