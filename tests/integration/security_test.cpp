// DDS-Security on real runs (issue 10): a secured launch gives the unsecured digest; a bad
// file fails closed before anything starts; and intruders — each its own process, on the
// run's own domain, partition and session — forge grants, statuses and actuator commands.
// Without security one forged grant takes a run down (so the intruder is real); with it, no
// forgery changes a single sample.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>

#include "process_runner.hpp"

namespace maglev::testing {
namespace {

using std::chrono::seconds;
namespace fs = std::filesystem;

fs::path shipped(const std::string& name) {
  return source_dir() / "scenarios" / name;
}
std::string exe(const std::string& name) {
  return (bin_dir() / name).string();
}

// A lab for `scenario`, as a lab would make it.
fs::path make_lab(const TempDir& dir, const fs::path& scenario) {
  const auto lab = dir.path("lab");
  const auto r =
      run_command({exe("maglev-security"), "init", lab.string(), "--scenario", scenario.string()},
                  seconds(120));
  if (r.exit_code != 0) throw std::runtime_error("maglev-security init failed: " + r.err);
  return lab;
}

struct Run {
  CommandResult result;
  nlohmann::json summary;
};

Run run(const fs::path& scenario, const TempDir& dir, const std::string& tag,
        std::vector<std::string> extra) {
  const auto summary = dir.path(tag + ".json");
  std::vector<std::string> argv = {exe("maglev-run"), scenario.string(), "--summary-json",
                                   summary.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Run out;
  out.result = run_command(argv, seconds(180));
  if (fs::exists(summary)) out.summary = read_json(summary);
  return out;
}

// One intruder: maglev-test-intruder forging `forge` on the launch (domain, session) until
// stopped; `extra` adds its identity and topic.
class Intruder {
 public:
  Intruder(int domain, const std::string& session, const std::string& forge,
           std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {exe("maglev-test-intruder"),
                                     "--domain",
                                     std::to_string(domain),
                                     "--session",
                                     session,
                                     "--forge",
                                     forge,
                                     "--for-s",
                                     "120"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    process_ = std::make_unique<Background>(argv, seconds(150));
  }
  // Stops it; what it managed (its JSON line).
  nlohmann::json stop() {
    process_->interrupt();
    const auto& r = process_->wait();
    // Its report is the last line that is a JSON object. Fast DDS's log thread writes its
    // refusals on the same stdout, and may write one right after the report, before its
    // newline: a log entry starts with a colour escape, so the report ends before it.
    std::string last;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("{\"", 0) == 0) last = line.substr(0, line.find('\x1b'));
    try {
      return nlohmann::json::parse(last);
    } catch (const std::exception&) {
      ADD_FAILURE() << "the intruder printed no report: " << r.out << r.err;
      return nlohmann::json::object();
    }
  }

 private:
  std::unique_ptr<Background> process_;
};

std::vector<std::string> as(const fs::path& lab, const std::string& identity) {
  return {"--security", lab.string(), "--identity", identity};
}

std::string short_bogie(const TempDir& dir) {
  return dir
      .write("bogie.pbtxt",
             scenario_variant(shipped("bogie_damped.pbtxt"), {{"duration_s", "1.5"}}))
      .string();
}

TEST(Security, ASecuredRunGivesTheUnsecuredDigest) {
  TempDir dir;
  const auto scenario = short_bogie(dir);
  const auto lab = make_lab(dir, scenario);
  const auto secured =
      run(scenario, dir, "secured",
          {"--security", lab.string(), "--domain", std::to_string(test_domain(0))});
  ASSERT_EQ(secured.result.exit_code, 0) << secured.result.err;
  EXPECT_EQ(secured.summary["digest"], fused_digest(scenario, dir));
}

TEST(Security, AMissingOrTamperedFileFailsClosedNamingItBeforeAnythingStarts) {
  TempDir dir;
  const auto scenario = short_bogie(dir);
  const auto lab = make_lab(dir, scenario);
  const auto key = lab / "identities" / "controller" / "key.pem";
  fs::remove(key);
  const auto missing = run(scenario, dir, "missing", {"--security", lab.string()});
  EXPECT_NE(missing.result.exit_code, 0);
  EXPECT_NE(missing.result.err.find(key.string()), std::string::npos) << missing.result.err;
  EXPECT_EQ(missing.result.err.find("running '"), std::string::npos)
      << "nothing started: " << missing.result.err;
  // A participant started by hand checks its own files too.
  const auto by_hand = run_command({exe("maglev-controller"), "--scenario", scenario,
                                    "--participant", "controller", "--security", lab.string()},
                                   seconds(60));
  EXPECT_NE(by_hand.exit_code, 0);
  EXPECT_NE(by_hand.err.find(key.string()), std::string::npos) << by_hand.err;

  // One byte of the signed permissions changed: the signature no longer matches.
  const auto permissions = lab / "identities" / "plant" / "permissions.p7s";
  std::string text;
  {
    std::ifstream in(permissions, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.find("<subscribe>");
  ASSERT_NE(at, std::string::npos);
  text[at + 1] = 'S';
  std::ofstream(permissions, std::ios::binary) << text;
  const auto tampered = run_command({exe("maglev-plant"), "--scenario", scenario, "--participant",
                                     "plant", "--security", lab.string()},
                                    seconds(60));
  EXPECT_NE(tampered.exit_code, 0);
  EXPECT_NE(tampered.err.find(permissions.string()), std::string::npos) << tampered.err;
}

TEST(Security, ADiscoveryServerWithSecurityIsRefusedSayingWhy) {
  TempDir dir;
  const auto scenario = short_bogie(dir);
  const auto lab = make_lab(dir, scenario);
  const auto r = run(scenario, dir, "ds",
                     {"--security", lab.string(), "--transport", "discovery-server",
                      "--discovery-server", "127.0.0.1:11888"});
  EXPECT_NE(r.result.exit_code, 0);
  EXPECT_NE(r.result.err.find("no secure discovery server"), std::string::npos) << r.result.err;
}

// Without security the same intruder takes the run down: the forgeries below are real.
TEST(Security, WithoutSecurityAForgedGrantAbortsTheRun) {
  TempDir dir;
  const auto scenario = short_bogie(dir);
  const int domain = test_domain(1);
  const std::string session = "0badc0ffee01";
  Intruder grant(domain, session, "grant");
  const auto r =
      run(scenario, dir, "open", {"--domain", std::to_string(domain), "--session", session});
  const auto report = grant.stop();
  EXPECT_NE(r.result.exit_code, 0);
  EXPECT_NE((r.result.out + r.result.err).find("forged abort grant"), std::string::npos)
      << r.result.err;
  EXPECT_GT(report.value("max_matched_readers", 0), 0) << report.dump();
}

TEST(Security, WithoutSecurityAForgedStatusAbortsTheRun) {
  TempDir dir;
  const auto scenario = short_bogie(dir);
  const int domain = test_domain(2);
  const std::string session = "0badc0ffee02";
  Intruder status(domain, session, "status",
                  {"--topic", "maglev/control/status/controller", "--status-name", "controller",
                   "--state", "FAILED"});
  const auto r =
      run(scenario, dir, "open", {"--domain", std::to_string(domain), "--session", session});
  status.stop();
  EXPECT_NE(r.result.exit_code, 0);
  EXPECT_NE(r.result.err.find("forged status"), std::string::npos) << r.result.err;
}

// The secured bogie run beside five intruders: two without credentials (a grant, commands),
// three with the sensors' valid identity (a grant, a DONE status on the controller's topic,
// and one naming the controller on its own topic). Nothing changes: the digest is the
// fused run's.
TEST(Security, IntrudersChangeNothingInASecuredRun) {
  TempDir dir;
  const auto scenario = short_bogie(dir);
  const auto lab = make_lab(dir, scenario);
  const std::string solo = fused_digest(scenario, dir);
  const int domain = test_domain(3);
  const std::string session = "5ecu7eda11ee";
  Intruder anonymous_grant(domain, session, "grant");
  Intruder anonymous_command(domain, session, "coil");
  auto with_sensors = [&](std::vector<std::string> more) {
    auto argv = as(lab, "sensors");
    argv.insert(argv.end(), more.begin(), more.end());
    return argv;
  };
  Intruder sensors_grant(domain, session, "grant", with_sensors({}));
  Intruder sensors_command(domain, session, "coil", with_sensors({}));
  Intruder controller_done(domain, session, "status",
                           with_sensors({"--topic", "maglev/control/status/controller",
                                         "--status-name", "controller", "--state", "DONE"}));
  Intruder done_on_own_topic(domain, session, "status",
                             with_sensors({"--topic", "maglev/control/status/sensors",
                                           "--status-name", "controller", "--state", "DONE"}));
  const auto r =
      run(scenario, dir, "secured",
          {"--domain", std::to_string(domain), "--session", session, "--security", lab.string()});
  const auto grant_report = anonymous_grant.stop();
  const auto command_report = anonymous_command.stop();
  const auto sensors_grant_report = sensors_grant.stop();
  const auto sensors_command_report = sensors_command.stop();
  const auto controller_done_report = controller_done.stop();
  const auto own_topic_report = done_on_own_topic.stop();
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  EXPECT_EQ(r.summary["digest"], solo);
  // Without credentials: its writers exist and write, and match nothing.
  for (const auto* report : {&grant_report, &command_report}) {
    EXPECT_EQ((*report)["writer"], "created") << report->dump();
    EXPECT_GT((*report)["written"].get<int>(), 100) << report->dump();
    EXPECT_EQ((*report)["max_matched_readers"], 0) << report->dump();
  }
  // A valid identity without the permission: Fast DDS refuses the writer itself.
  for (const auto* report :
       {&sensors_grant_report, &sensors_command_report, &controller_done_report})
    EXPECT_NE((*report)["writer"].get<std::string>().find("refused"), std::string::npos)
        << report->dump();
  // On its own status topic it may write, naming another participant: the clock ignores it.
  EXPECT_EQ(own_topic_report["writer"], "created") << own_topic_report.dump();
  // When its authentication with the clock completed during the run (Fast DDS 2.9.1 may take
  // its handshake resends past a short run under load), the clock saw it and ignored it.
  if (own_topic_report["max_matched_readers"].get<int>() > 0) {
    EXPECT_NE(r.result.err.find("status naming 'controller' on sensors's status topic: ignored"),
              std::string::npos)
        << r.result.err;
  } else {
    std::cout << "the own-topic intruder never matched the clock during the run\n";
  }
}

// Maggy: the PWM duties reach the H-bridge amplifier only from the controller's identity.
TEST(Security, OnlyTheControllerCommandsTheMaggyAmplifier) {
  TempDir dir;
  const auto design = dir.path("maggy.design.json");
  const auto scenario =
      dir.write("maggy.pbtxt", scenario_variant(shipped("maggy_hover.pbtxt"),
                                                {{"duration_s", "0.5"},
                                                 {"design_file", "\"" + design.string() + "\""}}))
          .string();
  const auto designed = run_command({exe("maglev-design"), "--scenario", scenario}, seconds(120));
  ASSERT_EQ(designed.exit_code, 0) << designed.err;
  const auto lab = make_lab(dir, scenario);
  const std::string solo = fused_digest(scenario, dir);
  const int domain = test_domain(4);
  const std::string session = "5ecu7eda11ef";
  Intruder anonymous(domain, session, "pwm");
  Intruder sensors(domain, session, "pwm", as(lab, "sensors"));
  const auto r =
      run(scenario, dir, "secured",
          {"--domain", std::to_string(domain), "--session", session, "--security", lab.string()});
  const auto anonymous_report = anonymous.stop();
  const auto sensors_report = sensors.stop();
  ASSERT_EQ(r.result.exit_code, 0) << r.result.err;
  EXPECT_EQ(r.summary["digest"], solo);
  EXPECT_EQ(anonymous_report["max_matched_readers"], 0) << anonymous_report.dump();
  EXPECT_NE(sensors_report["writer"].get<std::string>().find("refused"), std::string::npos)
      << sensors_report.dump();
}

}  // namespace
}  // namespace maglev::testing
