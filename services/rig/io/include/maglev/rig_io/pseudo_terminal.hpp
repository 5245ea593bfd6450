#pragma once
// A pseudo-terminal pair for the rig emulator: the emulator speaks on the master side, the
// bridge opens the slave's path as if it were the rig's USB serial device. Both sides raw.

#include <string>

#include "maglev/rig_io/file_descriptor.hpp"

namespace maglev::rig_io {

struct PseudoTerminal {
  FileDescriptor master;  // non-blocking
  // Kept open by the emulator: without it, the master reads EIO whenever no bridge has the
  // slave open (between runs).
  FileDescriptor slave;
  std::string slave_path;  // /dev/pts/N
};

// Throws std::runtime_error.
PseudoTerminal open_pseudo_terminal();

}  // namespace maglev::rig_io
