// The serial port against a real pseudo-terminal whose rig end stops reading (issue 12, row 9):
// a write the rig does not take returns within its bound, naming the device, instead of
// blocking the bridge's threads.
#include "maglev/rig_io/serial_port.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <vector>

#include "maglev/rig_io/pseudo_terminal.hpp"

namespace maglev::rig_io {
namespace {

using Clock = std::chrono::steady_clock;

TEST(SerialPort, AWriteTheRigDoesNotTakeFailsWithinItsBoundNamingTheDevice) {
  const PseudoTerminal pty = open_pseudo_terminal();
  const SerialPort port(pty.slave_path, 115200);
  const std::vector<std::uint8_t> packet(10, 0x55);
  // Nobody reads the master: the line fills (about 20 KB on Linux), then must time out.
  std::size_t written = 0;
  bool timed_out = false;
  std::string message;
  double last_write_ms = 0;
  while (written < 10'000'000 && !timed_out) {
    const auto start = Clock::now();
    try {
      port.write_all(packet, std::chrono::milliseconds(30));
      written += packet.size();
    } catch (const SerialWriteTimeout& error) {
      timed_out = true;
      message = error.what();
    }
    last_write_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  }
  ASSERT_TRUE(timed_out) << written << " bytes written to a line nobody reads";
  EXPECT_GT(written, 0U);
  EXPECT_GE(last_write_ms, 29.0);
  EXPECT_LT(last_write_ms, 1000.0);  // bounded: a few ms past the 30 ms on a loaded machine
  EXPECT_NE(message.find(pty.slave_path), std::string::npos) << message;
  EXPECT_NE(message.find("stopped reading"), std::string::npos) << message;
  // Best effort, never waits: the exit paths' zeros on a full line return (a blocking write
  // would hang the test here).
  port.write_noexcept(packet);
}

TEST(SerialPort, WritesCompleteWhileTheRigReads) {
  const PseudoTerminal pty = open_pseudo_terminal();
  const SerialPort port(pty.slave_path, 115200);
  const std::vector<std::uint8_t> packet = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  port.write_all(packet, std::chrono::milliseconds(100));
  std::vector<std::uint8_t> got(64);
  ssize_t n = -1;
  for (int i = 0; i < 100 && n <= 0; ++i) {
    n = ::read(pty.master.get(), got.data(), got.size());
    if (n <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(n, 10);
  got.resize(10);
  EXPECT_EQ(got, packet);
}

}  // namespace
}  // namespace maglev::rig_io
