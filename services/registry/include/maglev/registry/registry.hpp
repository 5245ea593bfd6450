#pragma once
// The one place where model kinds and signal types are known. Each rig (rigs/NAME) registers
// itself with one function, `void register_rig_NAME(Registry&)`, listed by its CMake call
// `maglev_register_rig(NAME LIBRARY)`; the build generates the list (cmake/registry.cmake).
// Everything else — the scenario loader and validator, the component factory, the DDS
// runtime's codecs, the recorder's schemas, the run summary and the plots — asks here.

#include <google/protobuf/message.h>

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "maglev/core/component.hpp"
#include "maglev/core/reading_channels.hpp"
#include "maglev/core/run_metrics.hpp"
#include "maglev/registry/config_check.hpp"
#include "maglev/registry/signal_codec.hpp"

namespace maglev::scenario {
class Scenario;
class Participant;
}  // namespace maglev::scenario

namespace maglev::registry {

// What a kind's factory and checks see besides their own configuration message.
struct KindContext {
  const scenario::Scenario& scenario;
  const scenario::Participant& participant;
  std::string key;  // the configuration's scenario path: "participant[2].ball_plant"
};

// A participant kind: one field of the scenario's `Participant.component` oneof.
struct ParticipantKind {
  std::string name;        // the oneof field's name: "ball_plant"
  std::string executable;  // the process that hosts it: "maglev-plant"
  // The component's ports, from its configuration alone: no model is built (a plan lists every
  // participant's ports; only the process hosting a participant builds its model).
  std::function<PortList(const google::protobuf::Message& config, const KindContext& context)>
      ports;
  // Builds the component; std::invalid_argument / std::domain_error / ModelError become a
  // scenario error at the participant's line.
  std::function<std::unique_ptr<Component>(const google::protobuf::Message& config,
                                           const KindContext& context)>
      make;
  // The configuration's own field checks (may be empty).
  std::function<void(const google::protobuf::Message& config, const KindContext& context,
                     ConfigCheck& check)>
      check;
  bool one_per_run = false;  // e.g. a rig bridge: one rig drives a run's steps
  // Watches the run rather than taking part (a shadow plant): what it publishes is recorded
  // and summarised, but its digest is left out of the run's, which adding one must not change.
  bool observer = false;
};

// Formats one section of the run summary's metrics (metrics[name]) as text lines.
struct SummarySection {
  std::string name;
  std::function<std::string(const nlohmann::json& section)> format;
};

// A panel of `maglev-rec plot` for recorded samples of one IDL type.
struct PlotSeries {
  std::string field;  // column path, e.g. "pole_gap_m[0]"
  std::string label;
  double scale = 1.0;  // SI value × scale = plotted value
};
struct PlotPanel {
  std::string title;
  std::string y_label;
  std::vector<PlotSeries> series;
};

class Registry {
 public:
  void add_kind(ParticipantKind kind);
  void add_codec(std::unique_ptr<SignalCodec> codec);
  void add_idl_file(std::string name, std::string text);
  void add_observer(std::function<std::unique_ptr<SignalObserver>()> factory);
  void add_summary(SummarySection section);
  void add_plot_panels(std::string idl_type, std::vector<PlotPanel> panels);
  // How sensor faults reach a reading type's channels (core/reading_channels.hpp).
  void add_reading_channels(SignalTypeId type, ReadingChannels channels);

  const ParticipantKind* find_kind(std::string_view name) const;
  const std::vector<ParticipantKind>& kinds() const { return kinds_; }
  const SignalCodec* find_codec(SignalTypeId type) const;
  const SignalCodec* find_codec(std::string_view idl_type_name) const;
  const std::vector<std::unique_ptr<SignalCodec>>& codecs() const { return codecs_; }
  // File name ("maglev_bogie.idl") -> text, every IDL file of the build.
  const std::map<std::string, std::string, std::less<>>& idl_files() const { return idl_files_; }
  RunObserver make_run_observer() const;
  const ReadingChannels* find_reading_channels(SignalTypeId type) const;
  const std::vector<SummarySection>& summary_sections() const { return summaries_; }
  // (IDL type, its panels), in registration order: the order of the default figure.
  const std::vector<std::pair<std::string, std::vector<PlotPanel>>>& plot_panels() const {
    return panels_;
  }

 private:
  std::vector<ParticipantKind> kinds_;
  std::vector<std::unique_ptr<SignalCodec>> codecs_;
  std::map<std::string, std::string, std::less<>> idl_files_;
  std::vector<std::function<std::unique_ptr<SignalObserver>()>> observers_;
  std::vector<SummarySection> summaries_;
  std::vector<std::pair<std::string, std::vector<PlotPanel>>> panels_;
  std::vector<std::pair<SignalTypeId, ReadingChannels>> readings_;
};

// The registry of this build, filled on first use by every registered rig.
const Registry& registry();

// Throws std::out_of_range naming the type when no rig registered a codec for it.
const SignalCodec& codec_for(SignalTypeId type);
template <SignalData T>
const SignalCodec& codec_for() {
  return codec_for(signal_type<T>());
}

}  // namespace maglev::registry
