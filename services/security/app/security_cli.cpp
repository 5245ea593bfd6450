#include "security_cli.hpp"

#include <fmt/format.h>

#include <optional>
#include <set>
#include <stdexcept>
#include <vector>

#include "maglev/runtime/cli.hpp"
#include "maglev/scenario/diagnostics.hpp"
#include "maglev/scenario/scenario.hpp"
#include "maglev/security/access_policy.hpp"
#include "maglev/security/check.hpp"
#include "maglev/security/init.hpp"
#include "maglev/security/layout.hpp"
#include "maglev/security/security_error.hpp"
#include "maglev/security/subject.hpp"

namespace maglev::security_cli {
namespace {

using runtime::UsageError;
using namespace maglev::security;

const std::set<std::string> kOptions = {"scenario",  "days", "not-before",
                                        "not-after", "lab",  "participant"};
const std::set<std::string> kFlags = {"force", "help"};

// Which options each command takes (the others are refused, not ignored).
const std::set<std::string>& allowed(const std::string& command) {
  static const std::set<std::string> init = {"scenario",  "days", "not-before",
                                             "not-after", "lab",  "force"};
  static const std::set<std::string> update = {"scenario", "days", "not-before", "not-after"};
  static const std::set<std::string> check = {"participant"};
  if (command == "init") return init;
  if (command == "update") return update;
  if (command == "check") return check;
  throw UsageError("unknown command '" + command + "' (expected init, update or check)");
}

std::optional<TimePoint> time_option(const runtime::CommandLine& args, const std::string& name) {
  const auto text = args.value(name);
  if (!text) return std::nullopt;
  const auto time = parse_utc(*text);
  if (!time)
    throw UsageError("--" + name + ": expected YYYY-MM-DD or YYYY-MM-DDTHH:MM:SS[Z] (UTC), got '" +
                     *text + "'");
  return time;
}

ValidityRequest validity_request(const runtime::CommandLine& args) {
  ValidityRequest request;
  request.not_before = time_option(args, "not-before");
  request.not_after = time_option(args, "not-after");
  if (const auto days = args.integer("days")) {
    if (*days < 1 || *days > 36500)
      throw UsageError("--days: expected 1 to 36500, got " + std::to_string(*days));
    if (request.not_after) throw UsageError("give --days or --not-after, not both");
    request.days = static_cast<int>(*days);
  }
  try {
    resolve_validity(request, now_utc());
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  }
  return request;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text.empty() ? "none" : text;
}

std::string period(const Validity& validity) {
  return format_utc(validity.not_before) + " .. " + format_utc(validity.not_after);
}

int init(const std::string& dir, const runtime::CommandLine& args, std::ostream& out) {
  const ValidityRequest validity = validity_request(args);
  const auto loaded = scenario::load_scenario(args.required("scenario"));
  InitOptions options;
  options.lab = args.value("lab").value_or(loaded.scenario.name());
  if (!is_valid_name(options.lab))
    throw UsageError("the lab label '" + options.lab +
                     "' (the scenario's name unless --lab) must be 1 to 64 characters of "
                     "[A-Za-z0-9_.-]: give --lab LABEL");
  options.validity = validity;
  options.overwrite = args.flag("force");
  const InitResult result = init_security(dir, loaded.plan, options);
  const SecurityLayout layout{dir};
  out << fmt::format(
      "maglev-security: lab '{}' in {} for {}, valid {}\n"
      "  CA          {}\n"
      "  CA key      {} (it signs everything here: keep it offline, off the lab machines)\n"
      "  governance  {} (encrypted: {})\n"
      "  identities  {}\n",
      result.lab, dir, loaded.file_label, period(result.validity), layout.ca_certificate().string(),
      layout.ca_key().string(), layout.governance_p7s().string(),
      joined(access_policy(loaded.plan).encrypted_topics()), joined(result.identities));
  return kExitOk;
}

int update(const std::string& dir, const runtime::CommandLine& args, std::ostream& out) {
  UpdateOptions options;
  options.validity = validity_request(args);
  const auto loaded = scenario::load_scenario(args.required("scenario"));
  const UpdateResult result = update_security(dir, loaded.plan, options);
  out << fmt::format(
      "maglev-security: lab '{}' in {} updated for {}: governance and every permissions "
      "re-signed, valid {}\n"
      "  new identities      {}\n"
      "  kept (same key)     {}\n"
      "  removed             {}\n",
      result.lab, dir, loaded.file_label, period(result.validity), joined(result.issued),
      joined(result.kept), joined(result.removed));
  if (!result.removed.empty())
    out << "  (copies of a removed identity stay valid until their permissions expire; only a "
           "new CA, `init --force`, revokes them)\n";
  return kExitOk;
}

int check(const std::string& dir, const runtime::CommandLine& args, std::ostream& out,
          std::ostream& err) {
  LabFiles lab;
  try {
    lab = check_lab_files(dir);
  } catch (const SecurityError& error) {
    err << "maglev-security: FAIL " << error.what() << "\n";
    return kExitProblem;
  }
  out << fmt::format("lab CA      {}  valid {}\ngovernance  {}  signed by the lab CA\n",
                     lab.ca_subject, period(lab.ca_validity), lab.governance.string());
  std::vector<std::string> names;
  if (const auto participant = args.value("participant")) {
    names.push_back(*participant);
  } else {
    names = identity_names(dir);
    if (names.empty()) {
      err << "maglev-security: FAIL " << SecurityLayout{dir}.identities().string()
          << ": no identities\n";
      return kExitProblem;
    }
  }
  int status = kExitOk;
  for (const auto& name : names) {
    try {
      const SecurityFiles files = check_security_files(dir, name);
      out << fmt::format("ok    {:<12} {}  certificate {}  permissions {}\n", name, files.subject,
                         period(files.certificate_validity), period(files.permissions_validity));
    } catch (const SecurityError& error) {
      err << fmt::format("FAIL  {:<12} {}\n", name, error.what());
      status = kExitProblem;
    }
  }
  return status;
}

}  // namespace

std::string usage() {
  return "usage: maglev-security init DIR --scenario FILE [--days N | --not-after TIME]\n"
         "                            [--not-before TIME] [--lab LABEL] [--force]\n"
         "       maglev-security update DIR --scenario FILE [--days N | --not-after TIME]\n"
         "                            [--not-before TIME]\n"
         "       maglev-security check DIR [--participant NAME]\n"
         "\n"
         "init    makes a lab CA, one identity per participant of the scenario (plus clock,\n"
         "        recorder and observer), the signed governance and permissions in DIR.\n"
         "        Validity 365 days from now unless given; TIME is YYYY-MM-DD[THH:MM:SS][Z],\n"
         "        UTC. LABEL (default: the scenario's name) is the subjects' OU. An existing\n"
         "        DIR is refused unless --force (a new CA: redeploy every identity).\n"
         "update  re-signs governance and permissions for a changed scenario with DIR's CA,\n"
         "        issues identities for new participants, removes those no longer in it.\n"
         "check   checks every identity (or NAME's) as a participant would load it, and\n"
         "        prints each with its validity.\n"
         "\n"
         "Exit codes: 0 fine, 1 a problem with the files (named), 4 bad usage or scenario.\n";
}

int run(int argc, char** argv, std::ostream& out, std::ostream& err) {
  try {
    const runtime::CommandLine args(argc, argv, kOptions, kFlags);
    if (args.flag("help")) {
      out << usage();
      return kExitOk;
    }
    const auto& words = args.positional();
    if (words.empty()) throw UsageError("no command");
    const std::string& command = words[0];
    const auto& accepted = allowed(command);
    if (words.size() != 2)
      throw UsageError(command + " takes one directory, got " + std::to_string(words.size() - 1) +
                       " arguments");
    for (const auto& option : kOptions)
      if (args.value(option) && accepted.count(option) == 0)
        throw UsageError("--" + option + " is not an option of " + command);
    if (args.flag("force") && accepted.count("force") == 0)
      throw UsageError("--force is not an option of " + command);
    const std::string& dir = words[1];
    if (command == "init") return init(dir, args, out);
    if (command == "update") return update(dir, args, out);
    return check(dir, args, out, err);
  } catch (const UsageError& error) {
    err << "maglev-security: " << error.what() << "\n\n" << usage();
    return kExitUsage;
  } catch (const scenario::ScenarioError& error) {
    err << "maglev-security: invalid scenario:\n" << error.what() << "\n";
    return kExitUsage;
  } catch (const SecurityError& error) {
    err << "maglev-security: " << error.what() << "\n";
    return kExitProblem;
  }
}

}  // namespace maglev::security_cli
