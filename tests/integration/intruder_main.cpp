// maglev-test-intruder: a hostile process on a run's domain and partition, for the security
// tests (issue 10). It joins like a participant would (the runtime's DdsContext: the run's
// transport and partition, DDS-Security when given an identity) and keeps forging one kind of
// sample until SIGINT/SIGTERM or --for-s, then prints what it managed as one JSON line.
//
//   maglev-test-intruder --domain N --run-id R --session S --forge KIND [--for-s S]
//       [--security DIR --identity NAME] [--topic T] [--status-name NAME] [--state DONE|FAILED]
//
//   grant    StepGrant{abort, reason "forged"} on maglev/control/grant
//   status   ParticipantStatus{name --status-name, state --state} on --topic (a status topic)
//   pwm      PwmCommand{full duty} on maggy/pwm_command, one per step stamp from 0
//   coil     CoilCommand{24 V} on bogie/coil_command, one per step stamp from 0
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "maglev/bogie/topics.hpp"
#include "maglev/core/topics.hpp"
#include "maglev/maggy/topics.hpp"
#include "maglev/runtime/cli.hpp"
#include "maglev/runtime/dds_context.hpp"
#include "maglev/runtime/process.hpp"
#include "maglev_bogiePubSubTypes.h"
#include "maglev_commonPubSubTypes.h"
#include "maglev_maggyPubSubTypes.h"

namespace {

using namespace maglev;
using eprosima::fastdds::dds::DataWriter;
using eprosima::fastdds::dds::PublicationMatchedStatus;
using eprosima::fastdds::dds::TypeSupport;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop = true;
}

template <typename PubSubType>
TypeSupport type_support() {
  return TypeSupport(std::make_unique<PubSubType>().release());
}

struct Forgery {
  DataWriter* writer = nullptr;
  std::function<void(std::uint64_t)> write_one;  // the k-th forged sample
};

struct Options {
  std::optional<long long> domain;
  std::optional<long long> run_id;
  std::string session;
  std::string forge;
  std::optional<double> for_s;
  std::optional<std::string> security;
  std::string identity = "intruder";
  std::string topic;
  std::string status_name;
  std::string state = "DONE";
};

void add_options(CLI::App& app, Options& o) {
  runtime::add_integer(app, "--domain", o.domain, 0, 232, "the run's DDS domain (default 0)");
  runtime::add_integer(app, "--run-id", o.run_id, 0, 0xffffffffLL, "the run id (default 1)");
  app.add_option("--session", o.session, "the launch's session")->type_name("S");
  app.add_option("--forge", o.forge, "what to forge")
      ->type_name("grant|status|pwm|coil")
      ->required()
      ->check(runtime::one_of({"grant", "status", "pwm", "coil"}));
  runtime::add_number(app, "--for-s", o.for_s, runtime::positive("s"),
                      "stop after this long (default 60)", "S");
  app.add_option("--security", o.security, "join with DDS-Security, from this lab")
      ->type_name("DIR");
  app.add_option("--identity", o.identity, "--security: whose identity (default intruder)")
      ->type_name("NAME");
  app.add_option("--topic", o.topic, "status: the status topic to write")->type_name("T");
  app.add_option("--status-name", o.status_name, "status: the participant it names")
      ->type_name("NAME");
  app.add_option("--state", o.state, "status: the state it claims (default DONE)")
      ->type_name("DONE|FAILED")
      ->check(runtime::one_of({"DONE", "FAILED"}));
  app.callback([&o] {
    if (o.forge == "status" && (o.topic.empty() || o.status_name.empty()))
      throw runtime::UsageError("--forge status needs --topic T and --status-name NAME");
  });
}

Forgery make_forgery(runtime::DdsContext& dds, const Options& args, std::uint32_t run_id) {
  const std::string& kind = args.forge;
  Forgery forgery;
  if (kind == "grant") {
    forgery.writer = dds.create_writer(
        dds.topic(runtime::kGrantTopic, type_support<control::StepGrantPubSubType>()),
        runtime::kControlWriterProfile);
    forgery.write_one = [writer = forgery.writer, run_id](std::uint64_t) {
      control::StepGrant grant;
      grant.run_id(run_id);
      grant.through_step(-1);
      grant.abort(true);
      grant.reason("forged abort grant (maglev-test-intruder)");
      writer->write(&grant);
    };
  } else if (kind == "status") {
    forgery.writer = dds.create_writer(
        dds.topic(args.topic, type_support<control::ParticipantStatusPubSubType>()),
        runtime::kControlWriterProfile);
    const bool done = args.state == "DONE";
    forgery.write_one = [writer = forgery.writer, run_id, done,
                         name = args.status_name](std::uint64_t) {
      control::ParticipantStatus status;
      status.name(name);
      status.run_id(run_id);
      status.state(done ? control::ParticipantState::DONE : control::ParticipantState::FAILED);
      status.completed_step(done ? 1'000'000'000 : -1);
      status.detail("forged status (maglev-test-intruder)");
      writer->write(&status);
    };
  } else if (kind == "pwm") {
    forgery.writer =
        dds.create_writer(dds.topic(topics::kMaggyPwm, type_support<maggy::PwmCommandPubSubType>()),
                          runtime::kDataWriterProfile);
    forgery.write_one = [writer = forgery.writer, run_id](std::uint64_t k) {
      maggy::PwmCommand command;
      command.stamp().run_id(run_id);
      command.stamp().step(k);
      command.duty() = {4096, 4096, 4096, 4096};
      writer->write(&command);
    };
  } else if (kind == "coil") {
    forgery.writer = dds.create_writer(
        dds.topic(topics::kBogieCoilCommand, type_support<bogie::CoilCommandPubSubType>()),
        runtime::kDataWriterProfile);
    forgery.write_one = [writer = forgery.writer, run_id](std::uint64_t k) {
      bogie::CoilCommand command;
      command.stamp().run_id(run_id);
      command.stamp().step(k);
      command.voltage_v() = {24.0, 24.0, 24.0, 24.0};
      writer->write(&command);
    };
  } else {
    throw runtime::UsageError("--forge " + kind + ": expected grant, status, pwm or coil");
  }
  return forgery;
}

}  // namespace

int main(int argc, char** argv) {
  nlohmann::json report;
  try {
    Options args;
    CLI::App app(
        "A hostile process on a run's domain and partition, for the security tests: it forges "
        "one\nkind of sample until SIGINT/SIGTERM or --for-s, then prints what it managed as one "
        "JSON line.",
        "maglev-test-intruder");
    add_options(app, args);
    app.footer("Exit codes: 0 done (what it managed: the JSON line), 1 failed, 4 bad usage.");
    if (const auto done = runtime::parse_command_line(app, argc, argv)) return *done;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    runtime::DdsSettings settings;
    settings.domain_id = static_cast<std::uint32_t>(args.domain.value_or(0));
    settings.run_id = static_cast<std::uint32_t>(args.run_id.value_or(1));
    settings.session = args.session;
    settings.qos_file = runtime::default_qos_file();
    if (const auto& dir = args.security) settings.security_dir = *dir;
    const std::string& identity = args.identity;
    report["identity"] = settings.security_dir.empty() ? "none" : identity;
    runtime::DdsContext dds("intruder", settings, runtime::DiscoveryRole::kClient, identity);
    Forgery forgery;
    try {
      forgery = make_forgery(dds, args, settings.run_id);
      report["writer"] = "created";
    } catch (const std::runtime_error& refused) {
      report["writer"] = std::string("refused: ") + refused.what();
    }
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(args.for_s.value_or(60));
    std::uint64_t written = 0;
    std::int32_t max_matched = 0;
    // A refused writer leaves nothing to try: it goes at once (its participant would only add
    // authentication handshakes to the run's).
    while (forgery.writer != nullptr && !g_stop && std::chrono::steady_clock::now() < until) {
      if (forgery.writer != nullptr) {
        forgery.write_one(written++);
        PublicationMatchedStatus matched;
        forgery.writer->get_publication_matched_status(matched);
        max_matched = std::max(max_matched, matched.current_count);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    report["written"] = written;
    report["max_matched_readers"] = max_matched;
    std::cout << report.dump() << std::endl;
    return 0;
  } catch (const std::exception& error) {
    report["error"] = error.what();
    std::cout << report.dump() << std::endl;
    return 1;
  }
}
