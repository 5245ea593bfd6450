#pragma once
// Strict text-to-number conversion for command lines and files: the whole text must be the
// number, and a double must be finite. nullopt otherwise (the caller says what was expected).

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <system_error>

namespace maglev {

inline std::optional<double> parse_finite_double(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

inline std::optional<int> parse_int(std::string_view text) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

}  // namespace maglev
