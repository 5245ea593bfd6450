// maglev-run's notices to its children: one line each, parsed back exactly; anything else
// on the pipe is not a notice.
#include "maglev/runtime/launcher_notices.hpp"

#include <gtest/gtest.h>

namespace maglev::runtime {
namespace {

TEST(LauncherNotices, ALostNoticeReadsBackAsWritten) {
  const LostProcess lost{"plant", "killed by signal 9 (Killed)"};
  std::string line = format_lost_notice(lost);
  ASSERT_EQ(line.back(), '\n');
  line.pop_back();
  const auto parsed = parse_lost_notice(line);
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->name, "plant");
  EXPECT_EQ(parsed->why, "killed by signal 9 (Killed)");
}

TEST(LauncherNotices, LinesThatAreNotNoticesAreRefused) {
  for (const char* line : {"", "lost", "lost ", "lost plant", "lost plant ", "lost  plant why",
                           "gone plant killed", "LOST plant killed"})
    EXPECT_FALSE(parse_lost_notice(line).has_value()) << "'" << line << "'";
}

}  // namespace
}  // namespace maglev::runtime
