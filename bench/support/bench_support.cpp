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
  launcher::ChildProcess run(label, argv);
  // The child's output is not needed; drain it so it never blocks on a full pipe.
  const auto drain = [](int fd) {
    char b[4096];
    while (read(fd, b, sizeof b) > 0) {
    }
  };
  std::thread drain_out(drain, run.stdout_fd());
  std::thread drain_err(drain, run.stderr_fd());
  int status = 0;
  waitpid(run.pid(), &status, 0);
  run.set_exited(status);
  drain_out.join();
  drain_err.join();
  std::ifstream in(summary);
  if (run.exit_code() != 0 || !in)
    throw std::runtime_error("maglev-run " + label + " failed (" + run.describe_exit() + ")");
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
