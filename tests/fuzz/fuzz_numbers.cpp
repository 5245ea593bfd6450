// The command-line number parsers (core/parse_number.hpp): whatever the text, a value only
// when the whole text is that number (it prints back to a text that parses to the same value),
// and option errors that quote the text.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "maglev/core/parse_number.hpp"

namespace {

struct OptionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class Integer>
void check_integer(std::string_view text) {
  const auto value = maglev::parse_integer<Integer>(text);
  if (!value) return;
  MAGLEV_FUZZ_CHECK(!text.empty(), "an empty text parsed");
  MAGLEV_FUZZ_CHECK(maglev::parse_integer<Integer>(std::to_string(*value)) == value,
                    "an integer does not read back");
  for (const char c : text)
    MAGLEV_FUZZ_CHECK((c >= '0' && c <= '9') || c == '-', "an integer with a stray character");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (const auto value = maglev::parse_finite_double(text)) {
    MAGLEV_FUZZ_CHECK(std::isfinite(*value), "a non-finite double was accepted");
    char buffer[64];
    const auto printed = std::to_chars(buffer, buffer + sizeof buffer, *value);
    MAGLEV_FUZZ_CHECK(maglev::parse_finite_double({buffer, printed.ptr}) == value,
                      "a double does not read back");
  }
  check_integer<int>(text);
  check_integer<std::int64_t>(text);
  check_integer<std::uint32_t>(text);
  check_integer<std::uint64_t>(text);
  MAGLEV_FUZZ_CHECK(maglev::parse_int(text) == maglev::parse_integer<int>(text),
                    "parse_int and parse_integer<int> disagree");
  try {
    const int value = maglev::option_int<OptionError>(text, "--n", 1);
    MAGLEV_FUZZ_CHECK(value >= 1, "option_int returned less than its minimum");
  } catch (const OptionError& error) {
    MAGLEV_FUZZ_CHECK(std::string(error.what()).find("option --n: expected an integer >= 1") == 0,
                      "option_int's error does not name the option");
  }
  try {
    const auto values = maglev::option_list<OptionError>(text, "--xyz", 3, "x,y,z in m");
    MAGLEV_FUZZ_CHECK(values.size() == 3, "option_list returned another count");
    for (const double v : values) MAGLEV_FUZZ_CHECK(std::isfinite(v), "a non-finite list value");
  } catch (const OptionError& error) {
    MAGLEV_FUZZ_CHECK(std::string(error.what()).find("option --xyz: expected ") == 0,
                      "option_list's error does not name the option");
  }
  return 0;
}
