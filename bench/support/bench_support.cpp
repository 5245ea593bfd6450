#include "bench_support.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "maglev/launcher/child_process.hpp"
#include "maglev/runtime/process.hpp"

namespace maglev::bench {

void drain(int fd) {
  char b[4096];
  while (read(fd, b, sizeof b) > 0) {
  }
}

void run_to_end(const std::string& label, const std::vector<std::string>& argv) {
  launcher::ChildProcess child(label, argv);
  std::thread out(drain, child.stdout_fd());
  std::thread err(drain, child.stderr_fd());
  int status = 0;
  waitpid(child.pid(), &status, 0);
  child.set_exited(status);
  out.join();
  err.join();
  if (child.exit_code() != 0)
    throw std::runtime_error(label + " failed (" + child.describe_exit() + ")");
}

nlohmann::json run_scenario(const std::string& text, const std::string& label, bool fused,
                            std::uint32_t domain, const std::vector<std::string>& extra) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto scenario = dir / fmt::format("maglev-bench-{}-{}.pbtxt", getpid(), label);
  const auto summary = dir / fmt::format("maglev-bench-{}-{}.json", getpid(), label);
  std::ofstream(scenario) << text;
  std::vector<std::string> argv = {(runtime::executable_dir() / "maglev-run").string(),
                                   scenario.string(),
                                   "--summary-json",
                                   summary.string(),
                                   "--domain",
                                   std::to_string(domain)};
  if (fused) argv.push_back("--fused");
  argv.insert(argv.end(), extra.begin(), extra.end());
  run_to_end("maglev-run " + label, argv);
  std::ifstream in(summary);
  if (!in) throw std::runtime_error("maglev-run " + label + " wrote no summary");
  nlohmann::json result = nlohmann::json::parse(in);
  std::filesystem::remove(scenario);
  std::filesystem::remove(summary);
  return result;
}

std::string replace_field(std::string text, const std::string& field, const std::string& value) {
  const auto at = text.find(field + ":");
  if (at == std::string::npos && field == "window_steps")
    return text + "\nlockstep { window_steps: " + value + " }\n";
  if (at == std::string::npos) throw std::runtime_error("bench scenario has no " + field);
  const auto end = text.find_first_of("\n#", at);
  return text.replace(at, end - at, field + ": " + value + " ");
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace maglev::bench
