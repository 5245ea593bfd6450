// The launcher's shared-memory sweep, on real files and real locks in a directory of the
// test's own: it removes only what the launch could have left — new since it began, of its
// own domain, unlocked and more than a second old — never another live launch's files.
#include "maglev/runtime/shm_janitor.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>

namespace maglev::runtime {
namespace {

namespace fs = std::filesystem;

class ShmJanitorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("maglev-shm-janitor-" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A Fast DDS file and its lock file, `age` old.
  void make(const std::string& base, std::chrono::seconds age) const {
    for (const auto& name : {base, base + "_el"}) {
      std::ofstream(dir_ / name) << "x";
      fs::last_write_time(dir_ / name, fs::file_time_type::clock::now() - age);
    }
  }
  bool exists(const std::string& name) const { return fs::exists(dir_ / name); }

  fs::path dir_;
};

constexpr std::uint32_t kDomain = 215;  // ports 61150..61399

TEST_F(ShmJanitorTest, RemovesOnlyOldUnlockedFilesOfItsOwnLaunchAndDomain) {
  make("fastrtps_port61161", std::chrono::seconds(5));  // there before the launch
  const ShmJanitor janitor(dir_, kDomain);
  make("fastrtps_port61163", std::chrono::seconds(5));  // left by a killed child
  make("fastrtps_0123456789abcdef", std::chrono::seconds(5));
  make("fastrtps_port7411", std::chrono::seconds(5));   // domain 0: another launch's
  make("fastrtps_port61165", std::chrono::seconds(0));  // just made, not locked yet
  make("fastrtps_fedcba9876543210", std::chrono::seconds(5));
  const int held = ::open((dir_ / "fastrtps_fedcba9876543210_el").c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);  // a live participant's segment

  EXPECT_EQ(janitor.sweep(), 2u);
  EXPECT_FALSE(exists("fastrtps_port61163"));
  EXPECT_FALSE(exists("fastrtps_port61163_el"));
  EXPECT_FALSE(exists("fastrtps_0123456789abcdef"));
  EXPECT_TRUE(exists("fastrtps_port61161")) << "there before the launch";
  EXPECT_TRUE(exists("fastrtps_port7411")) << "another domain's port";
  EXPECT_TRUE(exists("fastrtps_port61165")) << "too young: its owner may not have locked it";
  EXPECT_TRUE(exists("fastrtps_fedcba9876543210")) << "locked by its owner";
  ::close(held);
}

TEST_F(ShmJanitorTest, WithoutADomainEveryPortCounts) {
  const ShmJanitor janitor(dir_);
  make("fastrtps_port7411", std::chrono::seconds(5));
  EXPECT_EQ(janitor.sweep(), 1u);
  EXPECT_FALSE(exists("fastrtps_port7411"));
}

// A data-sharing pool's name carries the low 16 bits of its writer's pid (octets 4 and 5 of
// the GUID prefix, low first): kept while a process with them runs, removed once none does.
TEST_F(ShmJanitorTest, RemovesADataSharingPoolWhoseWritersProcessIsGone) {
  const auto pool = [](unsigned pid16) {
    char name[96];
    std::snprintf(name, sizeof name,
                  "fast_datasharing_01.0f.78.fd.%02x.%02x.9a.2e.00.00.00.00_0.0.1.3", pid16 & 0xFFu,
                  (pid16 >> 8) & 0xFFu);
    return std::string(name);
  };
  const auto low_pid_in_use = [](unsigned pid16) {
    for (const auto& entry : fs::directory_iterator("/proc")) {
      const std::string n = entry.path().filename().string();
      if (!n.empty() && n.find_first_not_of("0123456789") == std::string::npos &&
          (std::stoul(n) & 0xFFFFUL) == pid16)
        return true;
    }
    return false;
  };
  unsigned gone = 0xFFFF;
  while (low_pid_in_use(gone)) --gone;
  const unsigned mine = static_cast<unsigned>(getpid()) & 0xFFFFu;
  const ShmJanitor janitor(dir_, kDomain);
  for (const auto& name : {pool(gone), pool(mine)}) {
    std::ofstream(dir_ / name) << "x";
    fs::last_write_time(dir_ / name, fs::file_time_type::clock::now() - std::chrono::seconds(5));
  }
  EXPECT_EQ(janitor.sweep(), 1u);
  EXPECT_FALSE(exists(pool(gone)));
  EXPECT_TRUE(exists(pool(mine))) << "its writer's process runs";
}

}  // namespace
}  // namespace maglev::runtime
