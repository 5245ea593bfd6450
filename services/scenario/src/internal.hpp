#pragma once
// Shared by the scenario library's sources; not installed.

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maglev/core/component.hpp"
#include "maglev/core/fault.hpp"
#include "maglev/registry/config_check.hpp"
#include "maglev/scenario/diagnostics.hpp"
#include "maglev/scenario/plan.hpp"
#include "maglev/scenario/source_map.hpp"
#include "scenario.pb.h"

namespace maglev::scenario::detail {

using registry::kMaxTimeS;

// Collects diagnostics for one scenario: turns a field path into a position and a readable
// field name.
class DiagnosticSink {
 public:
  DiagnosticSink(std::string file, const Scenario& scenario, const SourceMap& locations)
      : file_(std::move(file)), scenario_(scenario), locations_(locations) {}

  void error(std::string_view key, std::string message);
  // One found elsewhere (the component factory's), kept with its own position and field.
  void add(Diagnostic diagnostic) { diagnostics_.push_back(std::move(diagnostic)); }
  bool has_errors() const { return !diagnostics_.empty(); }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  void throw_if_errors() const;
  SourceLocation location(std::string_view key) const { return locations_.find(key); }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  const Scenario& scenario_;
  const SourceMap& locations_;
  std::vector<Diagnostic> diagnostics_;
};

// `participant[1].bogie_plant.parameters.mass_kg` -> `participant[1] "plant"
// bogie_plant.parameters.mass_kg` (the name when the participant has one).
std::string display_field(const Scenario& scenario, std::string_view key);

using registry::format_number;
using registry::join_path;
std::string participant_key(std::size_t index);

using registry::nearest_whole;

SourceMap build_source_map(const google::protobuf::Message& message,
                           const google::protobuf::TextFormat::ParseInfoTree& tree);

// Field checks of the whole scenario; reports into `sink`.
void validate(const Scenario& scenario, DiagnosticSink& sink);

// "" when the participant has no component.
std::string_view component_kind(const Participant& participant);
std::string_view executable_for_kind(std::string_view kind);
// Whether the kind watches the run rather than taking part (registry ParticipantKind::observer).
bool observer_kind(std::string_view kind);
// The component kind that publishes `topic` (from each kind's declared outputs); "" if none.
std::string producer_kind_hint(std::string_view topic);

// Instantiates participant `index`; a model rejecting its configuration becomes a
// ScenarioError at the participant's location.
std::unique_ptr<Component> make_component_at(const Scenario& scenario, const SourceMap& locations,
                                             const std::string& file, std::size_t index);

// Participant `index`'s ports, remapped, from its kind without building its model; a
// configuration the kind rejects becomes a ScenarioError at the participant's location.
PortList ports_at(const Scenario& scenario, const SourceMap& locations, const std::string& file,
                  std::size_t index);

// The faults block against the plan (participants, their outputs and reading types); reports
// into `sink`.
std::vector<ScheduledFault> resolve_faults(const Scenario& scenario, const ScenarioPlan& plan,
                                           DiagnosticSink& sink);

// Throws ScenarioError with the wiring problems. Builds no model (see ports_at).
ScenarioPlan build_plan(const Scenario& scenario, const SourceMap& locations,
                        const std::string& file);

}  // namespace maglev::scenario::detail
