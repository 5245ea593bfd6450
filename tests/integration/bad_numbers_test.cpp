// Bad numbers on the command line of every maglev executable that takes one (issue 12, row
// 11): text where a number goes, a value that does not fit (4294967297 for a 32-bit count),
// a negative timeout. Each is a usage error — exit code 4, as README and each executable's
// header document — naming the option and what it accepts, before any participant starts
// (no process is launched, nothing joins DDS).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "process_runner.hpp"

namespace maglev::testing {
namespace {

struct BadNumber {
  std::string executable;
  std::vector<std::string> args;
  std::string expected;  // the start of the error: "--option: expected …"
};

std::string scenario(const std::string& name) {
  return (source_dir() / "scenarios" / name).string();
}

std::vector<BadNumber> cases() {
  const std::string bogie = scenario("bogie_damped.pbtxt");
  const std::string rig = scenario("maggy_rig_emulated.pbtxt");
  const std::vector<std::string> bridge = {"--scenario", rig, "--participant", "bridge"};
  const auto with = [](std::vector<std::string> base, std::vector<std::string> more) {
    base.insert(base.end(), more.begin(), more.end());
    return base;
  };
  return {
      {"maglev-run", {bogie, "--ready-timeout", "abc"}, "--ready-timeout: expected a number > 0 s"},
      {"maglev-run", {bogie, "--ready-timeout", "-1"}, "--ready-timeout: expected a number > 0 s"},
      {"maglev-run", {bogie, "--ready-timeout", "0"}, "--ready-timeout: expected a number > 0 s"},
      {"maglev-run",
       {bogie, "--progress-interval", "-0.5"},
       "--progress-interval: expected a number > 0 s"},
      {"maglev-run", {bogie, "--live-max-rate", "-3"}, "--live-max-rate: expected a number >= 0"},
      {"maglev-run", {bogie, "--domain", "4294967297"}, "--domain: expected 0..232"},
      {"maglev-run", {bogie, "--run-id", "-1"}, "--run-id: expected 0..4294967295"},
      {"maglev-clock",
       {"--scenario", bogie, "--ready-timeout", "-5"},
       "--ready-timeout: expected a number > 0 s"},
      {"maglev-clock",
       {"--scenario", bogie, "--stall-timeout", "abc"},
       "--stall-timeout: expected a number > 0 s"},
      {"maglev-clock",
       {"--scenario", bogie, "--progress-interval", "0"},
       "--progress-interval: expected a number > 0 s"},
      {"maglev-rig-bridge", with(bridge, {"--sensors", "4294967297"}),
       "--sensors: expected an integer in 1..3, got '4294967297'"},
      {"maglev-rig-bridge", with(bridge, {"--baud", "4294967297"}),
       "--baud: expected an integer in 1..4000000"},
      {"maglev-rig-bridge", with(bridge, {"--command-timeout-ms", "-20"}),
       "--command-timeout-ms: expected a number > 0 ms"},
      {"maglev-rig-bridge", with(bridge, {"--duty-limit", "70000"}),
       "--duty-limit: expected an integer in 1..4096"},
      {"maglev-rig-bridge",
       {"--probe", "--device", "/dev/null", "--seconds", "-1"},
       "--seconds: expected a number > 0 s"},
      {"maglev-rig-bridge",
       {"--probe", "--device", "/dev/null", "--sensors", "4294967297"},
       "--sensors: expected an integer in 1..3"},
      {"maglev-plant",
       {"--scenario", bogie, "--participant", "plant", "--domain", "-1"},
       "--domain: expected 0..232"},
      {"maglev-replay", {"missing.mcap", "--rate", "-2"}, "--rate: expected a number >= 0"},
      {"maglev-replay",
       {"missing.mcap", "--wait-readers", "abc"},
       "--wait-readers: expected a number >= 0 s"},
      {"maglev-rec",
       {"diff", "a.mcap", "b.mcap", "--tolerance", "-1"},
       "--tolerance: expected a number >= 0"},
      {"maglev-rig-emulator", {"--drop-rate", "2"}, "--drop-rate: expected a number in 0..1"},
      {"maglev-rig-emulator", {"--seed", "-1"}, "--seed: expected an integer in 0.."},
      {"maglev-rig-emulator",
       {"--rt-priority", "0"},
       "--rt-priority: expected an integer in 1..99"},
      {"maglev-rig-emulator", {"--duration-s", "-1"}, "--duration-s: expected a number > 0"},
      {"maglev-rig-emulator",
       {"--stop-reading-at-s", "-1"},
       "--stop-reading-at-s: expected a number in 0..86400 s"},
      {"maglev-rig-emulator",
       {"--garbage-bytes", "4294967297"},
       "--garbage-bytes: expected an integer in 1..4096"},
  };
}

TEST(BadNumbers, EveryExecutableRefusesThemAsUsageErrorsNamingTheOptionBeforeStarting) {
  for (const BadNumber& c : cases()) {
    std::vector<std::string> argv = {(bin_dir() / c.executable).string()};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    std::string line = c.executable;
    for (const auto& arg : c.args) line += " " + arg;
    const auto r = run_command(argv, std::chrono::seconds(30));
    const std::string output = r.out + r.err;
    EXPECT_EQ(r.exit_code, 4) << line << "\n" << output;
    EXPECT_NE(output.find(c.expected), std::string::npos) << line << "\n" << output;
    // Nothing started: maglev-run launched no process (their logs carry a [name] prefix).
    EXPECT_EQ(output.find("running '"), std::string::npos) << line << "\n" << output;
    EXPECT_EQ(output.find("[clock]"), std::string::npos) << line << "\n" << output;
  }
}

}  // namespace
}  // namespace maglev::testing
