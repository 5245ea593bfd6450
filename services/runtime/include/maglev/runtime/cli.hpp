#pragma once
// A small command-line parser shared by every maglev executable: --name VALUE options, flags,
// and positional arguments, with a usage text and clear errors.

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace maglev::runtime {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  // `options` take a value (--name VALUE or --name=VALUE); `flags` do not; `repeatable`
  // options may be given several times.
  CommandLine(int argc, char** argv, const std::set<std::string>& options,
              const std::set<std::string>& flags, const std::set<std::string>& repeatable = {});

  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::string required(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;
  std::optional<long long> integer(const std::string& name) const;
  std::optional<double> number(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

}  // namespace maglev::runtime
