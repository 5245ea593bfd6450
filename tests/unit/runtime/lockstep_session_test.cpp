// A task whose report throws — the recorder's sample batch a host cannot write — fails the
// participant with the reason, its on_end first (a rig's zeros), instead of the exception
// leaving the DDS listener's thread for std::terminate (issue 12, row 10). Real Fast DDS
// participants on loopback: the test is the clock, writing the grant.
#include "maglev/runtime/lockstep_session.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/participant_host.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev_commonPubSubTypes.h"

namespace maglev::runtime {
namespace {

using namespace eprosima::fastdds::dds;

class FailingReportTask final : public LockstepTask {
 public:
  std::string unmatched_connections() override { return {}; }
  void grant_through(std::int64_t step) override { completed_ = step; }
  std::int64_t completed_step() const override { return completed_; }
  bool finished() const override { return false; }
  bool blocked_on_grant() const override { return true; }
  std::string waiting_for() const override { return "the grant"; }
  void before_report() override {
    throw std::runtime_error("DDS write of the recorder's sample batch failed");
  }
  void on_end(RunEnd how, const std::string& why) override {
    end_how = how;
    end_why = why;
    ended = true;
  }
  std::atomic<bool> ended{false};
  RunEnd end_how = RunEnd::kComplete;
  std::string end_why;

 private:
  std::int64_t completed_ = -1;
};

TEST(LockstepSession, AReportThatThrowsInTheGrantListenerFailsTheParticipantWithItsReason) {
  DdsSettings settings;
  settings.domain_id = 200 + static_cast<std::uint32_t>(::getpid() % 30);
  settings.session = deployment::make_session_nonce();
  settings.qos_file = default_qos_file();
  DdsContext clock_dds("clock", settings);
  DataWriter* grants = clock_dds.create_writer(
      clock_dds.topic(kGrantTopic,
                      TypeSupport(std::make_unique<control::StepGrantPubSubType>().release())),
      kControlWriterProfile);

  FailingReportTask task;
  int code = -1;
  {
    DdsContext dds("p", settings);
    SessionOptions options;
    options.name = "p";
    options.window_steps = 2;
    options.ready_timeout_s = 20;
    options.liveliness_timeout_s = 30;  // the test's clock sends no heartbeats
    LockstepSession session(dds, options, task);
    std::thread runner([&] { code = session.run(); });
    // Grants until the session has heard one (it matches the writer on its own time).
    control::StepGrant grant;
    grant.run_id(1);
    grant.through_step(10);
    for (int i = 0; i < 2000 && !task.ended; ++i) {
      grants->write(&grant);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    runner.join();
  }
  EXPECT_EQ(code, kExitFailed);
  ASSERT_TRUE(task.ended);
  EXPECT_EQ(task.end_how, RunEnd::kFailed);
  EXPECT_EQ(task.end_why, "DDS write of the recorder's sample batch failed");
}

}  // namespace
}  // namespace maglev::runtime
