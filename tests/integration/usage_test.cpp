// Every executable in build/bin answers --help and -h with its usage on stdout (exit 0, nothing
// on stderr), and refuses an unknown option naming it on stderr with its usage exit code,
// nothing on stdout, before anything starts. The list is the build's: an executable added to
// build/bin without an entry here fails the test (and so does one that is no longer built).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;

// Each executable's usage exit code: 4 (runtime::kExitUsage) but for the two Maggy design tools,
// which document 2 for bad arguments (design_cli.hpp, model_cli.hpp).
const std::map<std::string, int> kUsageExitCodes = {
    {"maglev-amplifier", 4},
    {"maglev-bench-lockstep", 4},
    {"maglev-calibrate", 4},
    {"maglev-bench-maggy", 4},
    {"maglev-bench-mcap", 4},
    {"maglev-bench-rig", 4},
    {"maglev-bench-security", 4},
    {"maglev-clock", 4},
    {"maglev-controller", 4},
    {"maglev-design", 2},
    {"maglev-fuzz-corpus", 4},
    {"maglev-group", 4},
    {"maglev-live", 4},
    {"maglev-model", 2},
    {"maglev-plant", 4},
    {"maglev-rec", 4},
    {"maglev-recorder", 4},
    {"maglev-replay", 4},
    {"maglev-rig-bridge", 4},
    {"maglev-rig-emulator", 4},
    {"maglev-run", 4},
    {"maglev-security", 4},
    {"maglev-sensors", 4},
    {"maglev-test-intruder", 4},
};

// The executables build/bin holds (regular files with the execute bit).
std::set<std::string> built_executables() {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(bin_dir()))
    if (entry.is_regular_file() && ::access(entry.path().c_str(), X_OK) == 0)
      names.insert(entry.path().filename().string());
  return names;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

CommandResult run(const std::string& executable, std::vector<std::string> args) {
  args.insert(args.begin(), (bin_dir() / executable).string());
  return run_command(args, seconds(30));
}

TEST(Usage, TheListIsEveryExecutableTheBuildMade) {
  std::set<std::string> listed;
  for (const auto& [name, code] : kUsageExitCodes) listed.insert(name);
  const auto built = built_executables();
  for (const auto& name : built)
    EXPECT_TRUE(listed.count(name)) << name << " is in build/bin but not in kUsageExitCodes";
  for (const auto& name : listed)
    EXPECT_TRUE(built.count(name)) << name << " is listed but not in build/bin";
}

TEST(Usage, EveryExecutableAnswersHelpWithItsUsageOnStdout) {
  for (const auto& name : built_executables()) {
    for (const std::string help : {"--help", "-h"}) {
      const auto r = run(name, {help});
      EXPECT_EQ(r.exit_code, 0) << name << " " << help << "\n" << r.out << r.err;
      EXPECT_NE(lower(r.out).find("usage"), std::string::npos) << name << " " << help << "\n"
                                                               << r.out;
      EXPECT_NE(r.out.find(name), std::string::npos) << name << " " << help << "\n" << r.out;
      EXPECT_EQ(r.err, "") << name << " " << help;
    }
  }
}

TEST(Usage, EveryExecutableRefusesAnUnknownOptionNamingItWithItsUsageExitCode) {
  for (const auto& name : built_executables()) {
    const auto expected = kUsageExitCodes.find(name);
    if (expected == kUsageExitCodes.end()) continue;  // reported by the test above
    const auto r = run(name, {"--no-such-option"});
    EXPECT_EQ(r.exit_code, expected->second) << name << "\n" << r.err;
    EXPECT_NE(r.err.find(name + ": unknown option --no-such-option\n"), std::string::npos)
        << name << "\n"
        << r.err;
    EXPECT_NE(lower(r.err).find("usage: " + name), std::string::npos) << name << "\n" << r.err;
    EXPECT_EQ(r.out, "") << name;
  }
}

// The tools with commands: each command's own usage, and its own options only.
TEST(Usage, CommandsHaveTheirOwnUsageAndOptions) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"maglev-rec", {"info", "export", "plot", "summary", "diff", "recover"}},
      {"maglev-security", {"init", "update", "check"}},
      {"maglev-model", {"field", "force", "equilibrium", "linearize"}},
  };
  for (const auto& [name, words] : commands) {
    for (const auto& command : words) {
      const auto help = run(name, {command, "--help"});
      EXPECT_EQ(help.exit_code, 0) << name << " " << command << "\n" << help.err;
      EXPECT_NE(help.out.find("Usage: " + name + " " + command), std::string::npos)
          << name << " " << command << "\n"
          << help.out;
      EXPECT_EQ(help.err, "");
      const auto bad = run(name, {command, "--no-such-option"});
      EXPECT_EQ(bad.exit_code, kUsageExitCodes.at(name)) << name << " " << command;
      EXPECT_NE(bad.err.find("--no-such-option is not an option of " + command), std::string::npos)
          << name << " " << command << "\n"
          << bad.err;
      EXPECT_EQ(bad.out, "");
    }
    const auto none = run(name, {});
    EXPECT_EQ(none.exit_code, kUsageExitCodes.at(name)) << name;
    EXPECT_NE(none.err.find(name + ": expected a command: "), std::string::npos) << none.err;
  }
}

// Missing values and missing required options are named too, for the shared run options as for
// a program's own.
TEST(Usage, MissingValuesAndRequiredOptionsAreNamed) {
  const struct {
    std::string executable;
    std::vector<std::string> args;
    std::string expected;
  } cases[] = {
      {"maglev-plant", {"--participant", "plant"}, "maglev-plant: --scenario is required"},
      {"maglev-plant",
       {"--scenario", "x.pbtxt", "--participant", "plant", "--domain"},
       "maglev-plant: --domain needs a value (N)"},
      {"maglev-run", {}, "maglev-run: SCENARIO is required"},
      {"maglev-run",
       {"s.pbtxt", "--transport", "wifi"},
       "maglev-run: --transport: unknown transport 'wifi'"},
      {"maglev-run", {"s.pbtxt", "--session", "a b"}, "maglev-run: --session: "},
      {"maglev-run",
       {"s.pbtxt", "--record", "a", "--record", "b"},
       "maglev-run: --record given more than once"},
      {"maglev-clock",
       {"--scenario", "s.pbtxt", "--run-id", "x"},
       "maglev-clock: --run-id: expected 0..4294967295, got 'x'"},
      {"maglev-sensors",
       {"--scenario", "s.pbtxt", "--participant", "sensors", "--log-level", "loud"},
       "maglev-sensors: --log-level: expected trace, debug, info, warn"},
      {"maglev-rec", {"diff", "a.mcap"}, "maglev-rec: B is required"},
      {"maglev-rec", {"export", "a.mcap", "--csv", "o.csv"}, "maglev-rec: --topic is required"},
      {"maglev-live", {}, "maglev-live: give --scenario FILE (a live run) or one recording"},
      {"maglev-replay",
       {"r.mcap", "--scenario", "s.pbtxt", "--participant", "p"},
       "maglev-replay: RECORDING is for a paced replay, not with --scenario"},
      {"maglev-rig-bridge", {"--probe"}, "maglev-rig-bridge: --probe needs --device PATH"},
      {"maglev-rig-emulator",
       {"--stall-ms", "5"},
       "maglev-rig-emulator: --stall-ms and --stall-every-s go together"},
      {"maglev-design", {"--r"}, "maglev-design: --r needs a value (DUTY)"},
      {"maglev-calibrate", {"r.mcap"}, "maglev-calibrate: --fit is required"},
      {"maglev-model", {"force"}, "maglev-model: --state is required"},
      {"maglev-test-intruder",
       {"--forge", "status"},
       "maglev-test-intruder: --forge status needs --topic T and --status-name NAME"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.executable, c.args);
    std::string line = c.executable;
    for (const auto& arg : c.args) line += " " + arg;
    EXPECT_EQ(r.exit_code, kUsageExitCodes.at(c.executable)) << line << "\n" << r.err;
    EXPECT_EQ(r.err.rfind(c.expected, 0), 0u) << line << "\n" << r.err;
    EXPECT_NE(r.err.find("Usage: " + c.executable), std::string::npos) << line << "\n" << r.err;
    EXPECT_EQ(r.out, "") << line;
  }
}

}  // namespace
}  // namespace maglev::testing
