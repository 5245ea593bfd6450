// What every rig's runs can use: the replay of a recording as a participant, and the IDL file
// every run's types share (idl/maglev_common.idl: the step stamp, the control topics).
#include "maglev/recording/replay_source.hpp"
#include "maglev/registry/kind.hpp"
#include "maglev/scenario/plan.hpp"
#include "scenario.pb.h"

namespace maglev::registry::embedded {
std::vector<std::pair<std::string, std::string>> shared_idl_files();
}  // namespace maglev::registry::embedded

namespace maglev::registry {
namespace {

void check_replay(const scenario::Replay& replay, const KindContext& context, ConfigCheck& check) {
  if (!replay.has_file() || replay.file().empty())
    check.error(join_path(context.key, "file"),
                replay.has_file() ? "expected a file name" : std::string(kMissing));
  if (replay.topic_size() == 0)
    check.error(join_path(context.key, "topic"), "expected at least one topic to replay");
}

recording::ReplayConfig to_replay_config(const scenario::Replay& config,
                                         const KindContext& context) {
  recording::ReplayConfig replay;
  replay.file = config.file();
  replay.topics.assign(config.topic().begin(), config.topic().end());
  replay.period_steps = context.participant.period_steps();
  replay.base_step_ns = scenario::to_ns(context.scenario.base_step_s());
  replay.run_id = context.scenario.run_id();
  return replay;
}

}  // namespace

void register_rig_common(Registry& registry) {
  for (auto& [name, text] : embedded::shared_idl_files())
    registry.add_idl_file(std::move(name), std::move(text));
  registry.add_kind(make_kind<scenario::Replay>(
      "replay", "maglev-replay",
      [](const scenario::Replay& config, const KindContext& context) {
        return recording::ReplaySource::ports(to_replay_config(config, context));
      },
      [](const scenario::Replay& config, const KindContext& context) {
        return std::make_unique<recording::ReplaySource>(to_replay_config(config, context));
      },
      check_replay));
}

}  // namespace maglev::registry
