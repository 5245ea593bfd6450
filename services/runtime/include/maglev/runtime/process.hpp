#pragma once
// What every maglev process shares: logging set-up, stop signals, and where its files are.

#include <atomic>
#include <filesystem>
#include <string>

namespace maglev::runtime {

// spdlog to stderr, "[HH:MM:SS.mmm] [level] message"; level from --log-level or MAGLEV_LOG.
void setup_logging(const std::string& level);

// Set by maglev-run for its children (its pid).
inline constexpr const char* kLauncherPidVariable = "MAGLEV_LAUNCHER_PID";

// SIGINT/SIGTERM set the flag (and are otherwise ignored) so the process can shut down
// cleanly: the DDS entities are torn down and the exit code says what happened.
void install_stop_signals();
bool stop_requested();
int stop_signal();  // the signal that asked to stop, 0 if none

// Directory of the running executable (build/bin).
std::filesystem::path executable_dir();

// The shipped QoS profile file: $MAGLEV_QOS_FILE, else build/share/maglev/maglev_qos.xml next
// to the binaries, else the source tree's copy.
std::filesystem::path default_qos_file();

// Software version (git describe at build time).
const char* software_version();

}  // namespace maglev::runtime
