// The page's CDR layouts, against the bytes Fast DDS writes; and the run as a viewer sees it.
#include <gtest/gtest.h>

#include "maglev/live/cdr_layout.hpp"
#include "maglev/live/run_view.hpp"
#include "maglev/runtime/embedded_idl.hpp"
#include "maglev_common.h"

namespace maglev::live {
namespace {

TEST(CdrLayout, FollowsPlainCdrAlignmentAfterTheHeader) {
  const std::string idl = R"(
    module m { struct S { unsigned long a; double b; short c[3]; unsigned long long d; octet e; }; };
  )";
  const auto layout = layout_json(idl, "m::S");
  ASSERT_TRUE(layout.is_array());
  const auto offset = [&](const std::string& path) {
    for (const auto& c : layout)
      if (c["path"] == path) return c["offset"].get<int>();
    return -1;
  };
  EXPECT_EQ(offset("a"), 4);      // after the 4-byte encapsulation header
  EXPECT_EQ(offset("b"), 4 + 8);  // aligned to 8 from the byte after the header
  EXPECT_EQ(offset("c[0]"), 4 + 16);
  EXPECT_EQ(offset("c[2]"), 4 + 20);
  EXPECT_EQ(offset("d"), 4 + 24);
  EXPECT_EQ(offset("e"), 4 + 32);
  EXPECT_EQ(layout[1]["kind"], "f64");
  EXPECT_EQ(layout[2]["kind"], "i16");
}

TEST(CdrLayout, TheProjectsDataTypesHaveFixedLayouts) {
  const std::string idl = runtime::self_contained_idl("maglev_bogie.idl");
  const auto layout = layout_json(idl, "maglev::bogie::PlantState");
  ASSERT_TRUE(layout.is_array());
  EXPECT_EQ(layout[0]["path"], "stamp.run_id");
  EXPECT_EQ(layout[1]["path"], "stamp.step");
  EXPECT_EQ(layout[1]["offset"], 4 + 8);
  // A type with a string has no fixed layout.
  EXPECT_TRUE(layout_json(runtime::self_contained_idl("maglev_common.idl"),
                          "maglev::control::ParticipantStatus")
                  .is_null());
}

runtime::MonitoredStatus status(const std::string& name, int state, std::int64_t step,
                                const std::string& detail = "", const std::string& live = "") {
  runtime::MonitoredStatus s;
  s.name = name;
  s.state = state;
  s.completed_step = step;
  s.detail = detail;
  s.summary_json = live;
  return s;
}

TEST(RunView, FollowsTheRunAndNamesTheSlowest) {
  RunView view({"plant", "controller"}, 1000, 100'000);
  EXPECT_EQ(view.snapshot(0)["state"], "waiting");
  view.on_status(status("plant", control::READY, -1), 0.1);
  EXPECT_FALSE(view.all_ready());
  view.on_status(status("controller", control::STARTING, -1, "writer of bogie/gaps"), 0.1);
  EXPECT_EQ(view.snapshot(0.1)["state"], "starting");
  view.on_status(status("controller", control::READY, -1), 0.2);
  EXPECT_TRUE(view.all_ready());
  view.on_status(status("plant", control::RUNNING, 99), 1.0);
  view.on_status(status("controller", control::RUNNING, 49), 1.0);
  view.on_status(status("plant", control::RUNNING, 199), 2.0);
  view.on_status(status("controller", control::RUNNING, 149), 2.0);
  const auto s = view.snapshot(2.0);
  EXPECT_EQ(s["state"], "running");
  EXPECT_EQ(s["step"], 150);
  EXPECT_DOUBLE_EQ(s["sim_time_s"].get<double>(), 150 * 1e-4);
  EXPECT_DOUBLE_EQ(s["steps_per_s"].get<double>(), 100.0);  // 49 -> 149 in one second
  EXPECT_EQ(s["slowest"], "controller");
  EXPECT_EQ(s["participants"][1]["lag_steps"], 50);
}

TEST(RunView, AFailureIsAnEventWithItsReason) {
  RunView view({"plant"}, 1000, 100'000);
  view.on_status(status("plant", control::RUNNING, 10), 1.0);
  view.on_status(status("plant", control::FAILED, 10, "the bogie touched the rail"), 1.5);
  view.on_status(status("plant", control::FAILED, 10, "the bogie touched the rail"), 1.6);
  const auto s = view.snapshot(2.0);
  EXPECT_EQ(s["state"], "failed");
  ASSERT_EQ(s["events"].size(), 1u) << "once, however often it is repeated";
  EXPECT_EQ(s["events"][0]["what"], "plant failed: the bogie touched the rail");
  EXPECT_EQ(s["participants"][0]["state"], "failed");
}

TEST(RunView, TheRigsPacingAndReportedEvents) {
  RunView view({"rig"}, 1000, 1'000'000);
  const std::string live =
      R"({"rig":{"maggy":{"pacing":{"jitter_p99_us":420}}},"events":["command timeout"]})";
  view.on_status(status("rig", control::RUNNING, 5, "", live), 1.0);
  view.on_status(status("rig", control::RUNNING, 6, "", live), 1.1);
  const auto s = view.snapshot(1.1);
  EXPECT_EQ(s["pacing"]["source"], "rig");
  EXPECT_EQ(s["pacing"]["figures"]["jitter_p99_us"], 420);
  ASSERT_EQ(s["events"].size(), 1u);
  EXPECT_EQ(s["events"][0]["what"], "rig: command timeout");
}

TEST(RunView, CompleteAndAborted) {
  RunView view({"plant"}, 100, 100'000);
  view.on_status(status("plant", control::DONE, 99), 1.0);
  view.on_grant({99, 99, true, false, ""}, 1.0);
  EXPECT_EQ(view.snapshot(1.0)["state"], "complete");
  RunView aborted({"plant"}, 100, 100'000);
  aborted.on_grant({10, 99, false, true, "stalled: plant at step 10"}, 1.0);
  const auto s = aborted.snapshot(1.0);
  EXPECT_EQ(s["state"], "aborted");
  EXPECT_EQ(s["events"][0]["what"], "run aborted: stalled: plant at step 10");
}

}  // namespace
}  // namespace maglev::live
