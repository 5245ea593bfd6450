#include "maglev/runtime/process.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <string>

namespace maglev::runtime {
namespace {
std::atomic<int> g_stop_signal{0};

extern "C" void on_stop_signal(int signal_number) {
  g_stop_signal.store(signal_number);
}
}  // namespace

void setup_logging(const std::string& level) {
  auto logger = spdlog::stderr_color_mt("maglev");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  std::string chosen = level;
  if (chosen.empty()) {
    const char* env = std::getenv("MAGLEV_LOG");
    chosen = env != nullptr ? env : "info";
  }
  spdlog::set_level(spdlog::level::from_str(chosen));
}

void install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // Started by maglev-run: if the launcher dies (even by SIGKILL), stop too rather than
  // linger as an orphan holding DDS resources.
  if (const char* launcher = std::getenv(kLauncherPidVariable); launcher != nullptr) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (std::to_string(getppid()) != launcher) g_stop_signal.store(SIGTERM);
  }
}

bool stop_requested() {
  return g_stop_signal.load() != 0;
}
int stop_signal() {
  return g_stop_signal.load();
}

std::filesystem::path executable_dir() {
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::current_path() : self.parent_path();
}

std::filesystem::path default_qos_file() {
  if (const char* env = std::getenv("MAGLEV_QOS_FILE"); env != nullptr && *env != '\0') return env;
  const auto installed = executable_dir() / ".." / "share" / "maglev" / "maglev_qos.xml";
  if (std::filesystem::exists(installed)) return std::filesystem::weakly_canonical(installed);
  return MAGLEV_SOURCE_QOS_FILE;
}

const char* build_version();  // generated at build time (cmake/version.cmake)

const char* software_version() {
  return build_version();
}

}  // namespace maglev::runtime
