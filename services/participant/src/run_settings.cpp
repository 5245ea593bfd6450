#include "maglev/participant/run_settings.hpp"

#include "maglev/runtime/process.hpp"

namespace maglev::participant {

const std::set<std::string>& run_setting_options() {
  static const std::set<std::string> options = {"domain", "run-id", "qos", "log-level"};
  return options;
}

RunSettings run_settings(const runtime::CommandLine& args,
                         const maglev::scenario::Scenario& scenario) {
  RunSettings settings;
  settings.domain_id = scenario.domain_id();
  settings.run_id = scenario.run_id();
  if (const auto domain = args.integer("domain")) {
    if (*domain < 0 || *domain > 232)
      throw runtime::UsageError("--domain: expected 0..232, got " + std::to_string(*domain));
    settings.domain_id = static_cast<std::uint32_t>(*domain);
  }
  if (const auto run_id = args.integer("run-id")) {
    if (*run_id < 0 || *run_id > 0xffffffffLL)
      throw runtime::UsageError("--run-id: expected 0..4294967295, got " + std::to_string(*run_id));
    settings.run_id = static_cast<std::uint32_t>(*run_id);
  }
  settings.qos_file = args.value("qos").value_or(runtime::default_qos_file().string());
  settings.log_level = args.value("log-level").value_or("");
  return settings;
}

}  // namespace maglev::participant
