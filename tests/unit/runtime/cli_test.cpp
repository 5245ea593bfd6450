// Range-checked numbers on every maglev command line (issue 12, row 11): a value that does not
// parse, does not fit, or is out of range is a UsageError naming the option and the range —
// never wrapped (4294967297 → 1), clamped or passed on.
#include "maglev/runtime/cli.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

namespace maglev::runtime {
namespace {

CommandLine parse(std::vector<std::string> words) {
  words.insert(words.begin(), "maglev-test");
  std::vector<char*> argv;
  for (auto& word : words) argv.push_back(word.data());
  return CommandLine(static_cast<int>(argv.size()), argv.data(), {"n", "t"}, {});
}

std::string usage_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(CommandLine, IntegersOutOfRangeOrNotIntegersAreUsageErrorsNamingTheRange) {
  EXPECT_EQ(parse({"--n", "3"}).integer("n", 1, 3), 3);
  EXPECT_EQ(parse({}).integer("n", 1, 3), std::nullopt);
  for (const std::string bad :
       {"4294967297", "0", "-1", "4", "abc", "3x", "", "1e3", "99999999999999999999999"})
    EXPECT_EQ(usage_error([&] {
                parse({"--n", bad}).integer("n", 1, 3);
              }),
              "--n: expected an integer in 1..3, got '" + bad + "'");
}

TEST(CommandLine, NumbersOutOfRangeAreUsageErrorsNamingTheRangeAndUnit) {
  EXPECT_EQ(parse({"--t", "0.5"}).number("t", positive("s")), 0.5);
  EXPECT_EQ(usage_error([&] {
              parse({"--t", "0"}).number("t", positive("s"));
            }),
            "--t: expected a number > 0 s, got '0'");
  EXPECT_EQ(usage_error([&] {
              parse({"--t", "-2"}).number("t", positive("s"));
            }),
            "--t: expected a number > 0 s, got '-2'");
  EXPECT_EQ(usage_error([&] {
              parse({"--t", "abc"}).number("t", positive("s"));
            }),
            "--t: expected a number > 0 s, got 'abc'");
  EXPECT_EQ(usage_error([&] {
              parse({"--t", "nan"}).number("t", positive("s"));
            }),
            "--t: expected a number > 0 s, got 'nan'");
  EXPECT_EQ(usage_error([&] {
              parse({"--t", "inf"}).number("t", at_least(0, "s"));
            }),
            "--t: expected a number >= 0 s, got 'inf'");
  const NumberRange probability{0.0, 1.0, false, ""};
  EXPECT_EQ(parse({"--t", "1"}).number("t", probability), 1.0);
  EXPECT_EQ(usage_error([&] {
              parse({"--t", "1.5"}).number("t", probability);
            }),
            "--t: expected a number in 0..1, got '1.5'");
}

}  // namespace
}  // namespace maglev::runtime
