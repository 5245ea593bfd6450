#pragma once
// Runs real maglev executables for the integration tests: scenario variants in temp files,
// commands with a timeout, their output captured, and the summary JSON they write.

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace maglev::testing {

struct CommandResult {
  int exit_code = -1;  // -1 when killed by a signal
  int term_signal = 0;
  bool timed_out = false;
  std::string out;
  std::string err;
};

std::filesystem::path bin_dir();
std::filesystem::path source_dir();

// A scenario file's text, with `field: value` replaced for each pair (first occurrence).
std::string scenario_variant(const std::filesystem::path& base,
                             const std::vector<std::pair<std::string, std::string>>& replacements);

// A file in a per-test temp directory that is removed with the object.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  std::filesystem::path write(const std::string& name, const std::string& text) const;
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }

 private:
  std::filesystem::path dir_;
};

// Runs argv; `while_running` (if set) is called every 50 ms with the child's pid and the
// elapsed time, and may signal it.
CommandResult run_command(const std::vector<std::string>& argv, std::chrono::seconds timeout,
                          const std::function<void(int pid, double elapsed_s)>& while_running = {});

nlohmann::json read_json(const std::filesystem::path& path);

// The digest of `scenario` run in one process (maglev-run --fused; its summary in `dir`):
// what every distributed run of it must give. Throws when that run fails.
std::string fused_digest(const std::filesystem::path& scenario, const TempDir& dir);

// A command run on a thread of its own, for what runs beside the run under test; interrupt()
// sends it SIGINT.
class Background {
 public:
  explicit Background(std::vector<std::string> argv,
                      std::chrono::seconds timeout = std::chrono::seconds(240))
      : thread_([this, argv = std::move(argv), timeout] {
          result_ = run_command(argv, timeout, [this](int pid, double) {
            pid_ = pid;
            if (interrupt_) kill(pid, SIGINT);
          });
        }) {}
  ~Background() {
    if (thread_.joinable()) thread_.join();
  }
  void interrupt() { interrupt_ = true; }
  const CommandResult& wait() {
    if (thread_.joinable()) thread_.join();
    return result_;
  }

 private:
  CommandResult result_;
  std::atomic<bool> interrupt_{false};
  std::atomic<int> pid_{0};
  std::thread thread_;
};

// Every process whose command line contains all of `needles` (whole argv words).
std::vector<int> find_processes(const std::vector<std::string>& needles);

// A DDS domain id for this test process, so tests that run in parallel never meet.
int test_domain(int offset = 0);

}  // namespace maglev::testing
