#include "maglev/participant/run_settings.hpp"

#include "maglev/runtime/process.hpp"

namespace maglev::participant {

const std::set<std::string>& run_setting_options() {
  static const std::set<std::string> options = {"domain", "run-id", "qos", "log-level", "record"};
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
  if (scenario.has_record() || args.value("record")) {
    RecordSettings record;
    const auto& block = scenario.record();
    record.path = args.value("record").value_or(block.path());
    switch (block.compression()) {
      case maglev::scenario::Record::ZSTD:
        record.compression = "zstd";
        break;
      case maglev::scenario::Record::LZ4:
        record.compression = "lz4";
        break;
      case maglev::scenario::Record::NONE:
        record.compression = "";
        break;
    }
    record.chunk_size_bytes = block.chunk_size_bytes();
    record.flush_interval_s = block.flush_interval_s();
    record.batched = block.transport() == maglev::scenario::Record::BATCHED;
    settings.record = record;
  }
  return settings;
}

scenario::ScenarioPlan effective_plan(const scenario::LoadedScenario& loaded,
                                      const RunSettings& settings) {
  return settings.record ? scenario::with_recorder(loaded.plan, settings.record->batched)
                         : loaded.plan;
}

}  // namespace maglev::participant
