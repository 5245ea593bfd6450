#pragma once
// A small command-line parser shared by every maglev executable: --name VALUE options, flags,
// and positional arguments, with a usage text and clear errors.

#include <limits>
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

// What a numeric option accepts: [min, max], or (min, max] with above_min, in `unit`.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool above_min = false;
  std::string unit;              // "s", "ms", … ("" for none)
  std::string describe() const;  // "a number > 0 s", "a number in 0..1"
};
inline NumberRange positive(std::string unit) {
  return {0.0, std::numeric_limits<double>::infinity(), true, std::move(unit)};
}
inline NumberRange at_least(double min, std::string unit) {
  return {min, std::numeric_limits<double>::infinity(), false, std::move(unit)};
}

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
  // The same, range-checked: a value outside [min, max] is a UsageError naming the option and
  // the range ("--sensors: expected an integer in 1..3, got '4294967297'"), so that a bad
  // number is refused before anything starts, never wrapped or clamped.
  std::optional<long long> integer(const std::string& name, long long min, long long max) const;
  std::optional<double> number(const std::string& name, const NumberRange& range) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

}  // namespace maglev::runtime
