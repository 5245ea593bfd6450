#include "maglev/runtime/cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace maglev::runtime {

CommandLine::CommandLine(int argc, char** argv, const std::set<std::string>& options,
                         const std::set<std::string>& flags,
                         const std::set<std::string>& repeatable) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (flags.count(name) > 0) {
      if (inline_value) throw UsageError("--" + name + " takes no value");
      flags_.insert(name);
    } else if (options.count(name) > 0 || repeatable.count(name) > 0) {
      std::string value;
      if (inline_value) {
        value = *inline_value;
      } else {
        if (i + 1 >= argc) throw UsageError("--" + name + " needs a value");
        value = argv[++i];
      }
      auto& slot = values_[name];
      if (!slot.empty() && repeatable.count(name) == 0)
        throw UsageError("--" + name + " given twice");
      slot.push_back(value);
    } else {
      throw UsageError("unknown option --" + name);
    }
  }
}

std::optional<std::string> CommandLine::value(const std::string& name) const {
  const auto found = values_.find(name);
  if (found == values_.end() || found->second.empty()) return std::nullopt;
  return found->second.back();
}

std::string CommandLine::required(const std::string& name) const {
  const auto v = value(name);
  if (!v) throw UsageError("--" + name + " is required");
  return *v;
}

std::vector<std::string> CommandLine::values(const std::string& name) const {
  const auto found = values_.find(name);
  return found == values_.end() ? std::vector<std::string>{} : found->second;
}

std::optional<long long> CommandLine::integer(const std::string& name) const {
  const auto v = value(name);
  if (!v) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long long parsed = std::strtoll(v->c_str(), &end, 10);
  if (errno != 0 || end == v->c_str() || *end != '\0')
    throw UsageError("--" + name + ": expected an integer, got '" + *v + "'");
  return parsed;
}

std::optional<double> CommandLine::number(const std::string& name) const {
  const auto v = value(name);
  if (!v) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(v->c_str(), &end);
  if (errno != 0 || end == v->c_str() || *end != '\0' || !std::isfinite(parsed))
    throw UsageError("--" + name + ": expected a number, got '" + *v + "'");
  return parsed;
}

namespace {

std::string format_bound(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

std::string NumberRange::describe() const {
  const std::string suffix = unit.empty() ? "" : " " + unit;
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max && !above_min)
    return "a number in " + format_bound(min) + ".." + format_bound(max) + suffix;
  std::string text = "a number";
  if (has_min) text += (above_min ? " > " : " >= ") + format_bound(min) + suffix;
  if (has_min && has_max) text += " and";
  if (has_max) text += " <= " + format_bound(max) + suffix;
  return text;
}

std::optional<long long> CommandLine::integer(const std::string& name, long long min,
                                              long long max) const {
  const auto v = value(name);
  if (!v) return std::nullopt;
  const std::string expected = "--" + name + ": expected an integer in " + std::to_string(min) +
                               ".." + std::to_string(max) + ", got '" + *v + "'";
  errno = 0;
  char* end = nullptr;
  const long long parsed = std::strtoll(v->c_str(), &end, 10);
  if (errno != 0 || end == v->c_str() || *end != '\0' || parsed < min || parsed > max)
    throw UsageError(expected);
  return parsed;
}

std::optional<double> CommandLine::number(const std::string& name, const NumberRange& range) const {
  const auto v = value(name);
  if (!v) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(v->c_str(), &end);
  const bool in_range =
      (range.above_min ? parsed > range.min : parsed >= range.min) && parsed <= range.max;
  if (errno != 0 || end == v->c_str() || *end != '\0' || !std::isfinite(parsed) || !in_range)
    throw UsageError("--" + name + ": expected " + range.describe() + ", got '" + *v + "'");
  return parsed;
}

}  // namespace maglev::runtime
