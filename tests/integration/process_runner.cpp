#include "process_runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "maglev/launcher/child_process.hpp"

namespace maglev::testing {

std::filesystem::path bin_dir() {
  return MAGLEV_BIN_DIR;
}
std::filesystem::path source_dir() {
  return MAGLEV_SOURCE_DIR;
}

std::string scenario_variant(const std::filesystem::path& base,
                             const std::vector<std::pair<std::string, std::string>>& replacements) {
  std::ifstream in(base);
  if (!in) throw std::runtime_error("cannot read " + base.string());
  std::string text((std::istreambuf_iterator<char>(in)), {});
  for (const auto& [field, value] : replacements) {
    const auto at = text.find(field + ":");
    if (at == std::string::npos) throw std::runtime_error(base.string() + " has no " + field);
    // Replace the value token only: it ends at a blank, a comment or a closing brace.
    const auto value_start = text.find_first_not_of(" \t", at + field.size() + 1);
    const auto value_end = text.find_first_of(" \t\n#}", value_start);
    text.replace(value_start, value_end - value_start, value);
  }
  return text;
}

TempDir::TempDir() {
  std::random_device random;
  dir_ = std::filesystem::temp_directory_path() /
         ("maglev-test-" + std::to_string(getpid()) + "-" + std::to_string(random()));
  std::filesystem::create_directories(dir_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

std::filesystem::path TempDir::write(const std::string& name, const std::string& text) const {
  const auto file = dir_ / name;
  std::ofstream(file) << text;
  return file;
}

CommandResult run_command(const std::vector<std::string>& argv, std::chrono::seconds timeout,
                          const std::function<void(int, double)>& while_running) {
  launcher::ChildProcess child("test", argv);
  CommandResult result;
  const auto started = std::chrono::steady_clock::now();
  char buffer[65536];
  int status = 0;
  bool exited = false;
  while (!exited || child.stdout_fd() >= 0 || child.stderr_fd() >= 0) {
    std::vector<pollfd> fds;
    if (child.stdout_fd() >= 0) fds.push_back({child.stdout_fd(), POLLIN, 0});
    if (child.stderr_fd() >= 0) fds.push_back({child.stderr_fd(), POLLIN, 0});
    if (!fds.empty()) poll(fds.data(), fds.size(), 50);
    for (const auto& p : fds) {
      if ((p.revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      const ssize_t n = read(p.fd, buffer, sizeof buffer);
      const bool is_out = p.fd == child.stdout_fd();
      if (n > 0) {
        (is_out ? result.out : result.err).append(buffer, static_cast<std::size_t>(n));
      } else if (is_out) {
        child.close_stdout();
      } else {
        child.close_stderr();
      }
    }
    if (!exited && waitpid(child.pid(), &status, WNOHANG) == child.pid()) {
      child.set_exited(status);
      exited = true;
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (!exited && while_running) while_running(child.pid(), elapsed);
    if (!exited && elapsed > static_cast<double>(timeout.count())) {
      result.timed_out = true;
      child.send_signal(SIGKILL);
    }
    if (fds.empty() && !exited) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  result.exit_code = child.exit_code();
  result.term_signal = child.term_signal();
  return result;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("no JSON file at " + path.string());
  return nlohmann::json::parse(in);
}

std::string fused_digest(const std::filesystem::path& scenario, const TempDir& dir) {
  const auto summary = dir.path("fused.json");
  const auto r = run_command({(bin_dir() / "maglev-run").string(), scenario.string(), "--fused",
                              "--summary-json", summary.string()},
                             std::chrono::seconds(120));
  if (r.exit_code != 0) throw std::runtime_error("fused run failed: " + r.err);
  return read_json(summary)["digest"];
}

std::vector<int> find_processes(const std::vector<std::string>& needles) {
  std::vector<int> pids;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline;
    try {
      std::ifstream in(entry.path() / "cmdline");
      cmdline.assign(std::istreambuf_iterator<char>(in), {});
    } catch (const std::exception&) {
      continue;  // the process exited while we read it (libstdc++ throws on ESRCH)
    }
    std::vector<std::string> words;
    std::stringstream split(cmdline);
    for (std::string word; std::getline(split, word, '\0');) words.push_back(word);
    bool all = !words.empty();
    for (const auto& needle : needles)
      all = all && std::find(words.begin(), words.end(), needle) != words.end();
    if (all) pids.push_back(std::stoi(name));
  }
  return pids;
}

int test_domain(int offset) {
  // Domains 10..199 (the benchmark smoke runs use 211 and up). A hash of pid and offset alone
  // let two test processes running at once meet on one domain — and every test run has run
  // id 1 — so each domain is claimed with an flock on /tmp/maglev-test-domain-N.lock, held
  // until this process exits.
  constexpr int kFirst = 10;
  constexpr int kCount = 190;
  static std::mutex mutex;
  static std::map<int, int> claimed;  // offset → domain
  const std::lock_guard lock(mutex);
  if (const auto it = claimed.find(offset); it != claimed.end()) return it->second;
  const int start = static_cast<int>((static_cast<long>(getpid()) + 97L * offset) % kCount);
  for (int i = 0; i < kCount; ++i) {
    const int domain = kFirst + (start + i) % kCount;
    bool mine = false;
    for (const auto& [other, taken] : claimed) mine = mine || taken == domain;
    if (mine) continue;
    const std::string path = "/tmp/maglev-test-domain-" + std::to_string(domain) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {  // fd stays open: the claim lasts the process
      claimed[offset] = domain;
      return domain;
    }
    ::close(fd);
  }
  return kFirst + start;  // every domain claimed: share one rather than fail
}

}  // namespace maglev::testing
