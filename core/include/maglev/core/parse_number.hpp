#pragma once
// Strict text-to-number conversion for command lines and files: the whole text must be the
// number, and a double must be finite. nullopt otherwise (the caller says what was expected).

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace maglev {

inline std::optional<double> parse_finite_double(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

// Decimal, optional leading '-' for signed types, no '+', no spaces, no overflow.
template <class Integer>
std::optional<Integer> parse_integer(std::string_view text) {
  Integer value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

inline std::optional<int> parse_int(std::string_view text) {
  return parse_integer<int>(text);
}

// A command-line option's value, or Error("option --x: expected …, got '…'").
template <class Error>
double option_double(std::string_view text, const std::string& option) {
  if (const auto value = parse_finite_double(text)) return *value;
  throw Error("option " + option + ": expected a finite number, got '" + std::string(text) + "'");
}

template <class Error>
int option_int(std::string_view text, const std::string& option, int minimum) {
  const auto value = parse_int(text);
  if (!value || *value < minimum)
    throw Error("option " + option + ": expected an integer >= " + std::to_string(minimum) +
                ", got '" + std::string(text) + "'");
  return *value;
}

// Exactly `count` comma-separated finite numbers; `what` names them ("x,y,z in m").
template <class Error>
std::vector<double> option_list(std::string_view text, const std::string& option, std::size_t count,
                                std::string_view what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    values.push_back(option_double<Error>(text.substr(start, comma - start), option));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() != count)
    throw Error("option " + option + ": expected " + std::to_string(count) +
                " comma-separated numbers (" + std::string(what) + "), got " +
                std::to_string(values.size()) + " in '" + std::string(text) + "'");
  return values;
}

}  // namespace maglev
