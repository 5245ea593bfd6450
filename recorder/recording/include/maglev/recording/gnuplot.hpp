#pragma once
// Drawing PNGs with gnuplot (maglev-rec plot, maglev-calibrate): a private scratch directory
// for the data files and the script, quoting, and running the script.

#include <filesystem>
#include <string>

namespace maglev::recording {

// A directory made by mkdtemp(3) under the temporary directory ($TMPDIR or /tmp): unique, mode
// 0700, never an existing path; removed with its contents when this goes out of scope.
class PrivateTempDir {
 public:
  explicit PrivateTempDir(const std::string& prefix);
  ~PrivateTempDir();
  PrivateTempDir(const PrivateTempDir&) = delete;
  PrivateTempDir& operator=(const PrivateTempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A gnuplot string literal ("…", with " and \ escaped).
std::string gnuplot_quote(const std::string& text);

// Writes `script` to dir/plot.gp and runs gnuplot on it; throws with gnuplot's output when it
// fails (or is not installed: gnuplot-nox).
void run_gnuplot(const std::filesystem::path& dir, const std::string& script);

}  // namespace maglev::recording
