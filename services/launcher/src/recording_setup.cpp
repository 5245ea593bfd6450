#include "maglev/launcher/recording_setup.hpp"

#include "maglev/runtime/signal_codec.hpp"
#include "maglev/scenario/faults.hpp"

namespace maglev::launcher {

recording::RecordingInfo recording_info(const scenario::LoadedScenario& loaded,
                                        const scenario::ScenarioPlan& plan,
                                        const participant::RunSettings& settings,
                                        const std::string& mode) {
  recording::RecordingInfo info;
  info.scenario_name = loaded.scenario.name();
  info.scenario_file = loaded.file_label;
  info.scenario_text = loaded.text;
  info.seed = loaded.scenario.seed();
  info.run_id = settings.dds.run_id;
  info.domain_id = settings.dds.domain_id;
  info.base_step_ns = plan.base_step_ns;
  info.total_steps = plan.total_steps;
  info.mode = mode;
  for (const auto& input : plan.participant(scenario::kRecorderName).inputs) {
    const auto& codec = runtime::codec_for(input.signal_type);
    const auto& producer = plan.participant(plan.producer_of_topic.at(input.topic));
    info.topics.push_back({input.topic, std::string(codec.idl_type_name()),
                           std::string(codec.idl_file()), producer.name, producer.period_steps});
  }
  for (const scenario::FaultEvent& event : scenario::fault_events(loaded))
    info.events.push_back({event.step, event.sim_time_ns, event.fault->participant,
                           std::string(fault_kind_name(event.fault->kind)), event.active,
                           event.fault->describe()});
  return info;
}

recording::RecordOptions record_options(const participant::RecordSettings& record) {
  recording::RecordOptions out;
  out.path = record.path;
  out.compression = mcap::parse_compression(record.compression).value_or(mcap::Compression::kZstd);
  out.chunk_size_bytes = record.chunk_size_bytes;
  out.flush_interval_s = record.flush_interval_s;
  return out;
}

}  // namespace maglev::launcher
