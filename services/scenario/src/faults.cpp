// The faults block: checked against the plan when the scenario is loaded, resolved to base
// steps, and reported (recording events, summary).

#include "maglev/scenario/faults.hpp"

#include <algorithm>
#include <cmath>

#include "internal.hpp"
#include "maglev/core/rng.hpp"
#include "maglev/registry/registry.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::scenario {
namespace detail {
namespace {

constexpr std::uint32_t kMaxDelaySamples = 1000;
constexpr double kMaxPauseS = 3600.0;

class FaultCheck : public registry::ConfigCheck {
 public:
  explicit FaultCheck(DiagnosticSink& sink)
      : ConfigCheck([&sink](std::string_view key,
                            std::string message) { sink.error(key, std::move(message)); },
                    [&sink](std::string_view key) { return sink.location(key).line; }) {}
};

// The fault's oneof field, nullptr when none is set.
const google::protobuf::FieldDescriptor* kind_field(const Fault& fault) {
  const auto* oneof = Fault::descriptor()->FindOneofByName("kind");
  return fault.GetReflection()->GetOneofFieldDescriptor(fault, oneof);
}

FaultKind kind_of(Fault::KindCase kind) {
  switch (kind) {
    case Fault::kSensorStuck:
      return FaultKind::kSensorStuck;
    case Fault::kSensorDropout:
      return FaultKind::kSensorDropout;
    case Fault::kSensorBias:
      return FaultKind::kSensorBias;
    case Fault::kSensorNoise:
      return FaultKind::kSensorNoise;
    case Fault::kCoilOpen:
      return FaultKind::kCoilOpen;
    case Fault::kCoilShort:
      return FaultKind::kCoilShort;
    case Fault::kSupplySag:
      return FaultKind::kSupplySag;
    case Fault::kCurrentLimit:
      return FaultKind::kCurrentLimit;
    case Fault::kTopicDelay:
      return FaultKind::kTopicDelay;
    case Fault::kTopicLoss:
      return FaultKind::kTopicLoss;
    case Fault::kPause:
      return FaultKind::kPause;
    case Fault::kKill:
      return FaultKind::kKill;
    case Fault::KIND_NOT_SET:
      break;
  }
  return FaultKind::kKill;
}

// A time that must be a whole number of base steps: the step, or nullopt (reported).
std::optional<std::int64_t> whole_steps(FaultCheck& check, const std::string& key, const char* name,
                                        double seconds, std::int64_t base_step_ns) {
  if (!check.non_negative(key, name, seconds) || !check.time(key, name, seconds))
    return std::nullopt;
  const auto ns = nearest_whole(seconds * 1e9);
  if (!ns || *ns % base_step_ns != 0) {
    check.error(join_path(key, name), "expected a whole number of base steps (" +
                                          format_number(static_cast<double>(base_step_ns) * 1e-9) +
                                          " s), got " + format_number(seconds) + " s");
    return std::nullopt;
  }
  return *ns / base_step_ns;
}

// Resolves the topic a sensor or link fault names (unset: the participant's only output that
// fits) and checks its channel.
void resolve_topic(FaultCheck& check, const std::string& key, const ParticipantPlan& me,
                   bool needs_readings, const std::string& topic, bool has_channel,
                   std::int32_t channel, ScheduledFault& out) {
  const auto readings = [](const PortDecl& port) {
    return registry::registry().find_reading_channels(port.signal_type);
  };
  std::vector<const PortDecl*> fitting;
  for (const PortDecl& port : me.outputs)
    if (!needs_readings || readings(port) != nullptr) fitting.push_back(&port);
  std::string listed;
  for (const PortDecl* port : fitting) listed += (listed.empty() ? "" : ", ") + port->topic;
  const std::string what = needs_readings ? "output with sensor readings" : "output";
  const PortDecl* chosen = nullptr;
  if (topic.empty()) {
    if (fitting.size() != 1) {
      check.error(join_path(key, "topic"), fitting.empty()
                                               ? "participant '" + me.name + "' has no " + what
                                               : "participant '" + me.name + "' has several (" +
                                                     listed + "): expected a topic");
      return;
    }
    chosen = fitting.front();
  } else {
    for (const PortDecl* port : fitting)
      if (port->topic == topic) chosen = port;
    if (chosen == nullptr) {
      check.error(join_path(key, "topic"), "participant '" + me.name + "' has no " + what +
                                               " on '" + topic + "'" +
                                               (listed.empty() ? "" : " (it has: " + listed + ")"));
      return;
    }
  }
  out.topic = chosen->topic;
  if (!has_channel) return;
  const ReadingChannels* channels = readings(*chosen);
  const std::size_t count = channels != nullptr ? channels->max_channels : 0;
  if (channel < 0 || static_cast<std::size_t>(channel) >= count)
    check.error(join_path(key, "channel"), "expected a channel 0.." +
                                               std::to_string(count == 0 ? 0 : count - 1) + " of " +
                                               std::string(signal_name(chosen->signal_type)) +
                                               ", got " + std::to_string(channel));
  else
    out.channel = static_cast<std::size_t>(channel);
}

void resolve_coil(FaultCheck& check, const std::string& key, bool has_coil, std::int32_t coil,
                  ScheduledFault& out) {
  if (!has_coil) return;
  // The upper bound is the model's (CoilFaultTarget::coil_count), checked when it is built.
  if (coil < 0)
    check.error(join_path(key, "coil"), "expected a coil index >= 0, got " + std::to_string(coil));
  else
    out.channel = static_cast<std::size_t>(coil);
}

// The kind's own fields.
void resolve_kind(FaultCheck& check, const std::string& key, const Fault& fault,
                  const ParticipantPlan& me, ScheduledFault& out) {
  const std::string sub = join_path(key, kind_field(fault)->name());
  switch (fault.kind_case()) {
    case Fault::kSensorStuck:
    case Fault::kSensorDropout: {
      const SensorFault& f =
          fault.has_sensor_stuck() ? fault.sensor_stuck() : fault.sensor_dropout();
      resolve_topic(check, sub, me, true, f.topic(), f.has_channel(), f.channel(), out);
      return;
    }
    case Fault::kSensorBias: {
      const SensorBias& f = fault.sensor_bias();
      resolve_topic(check, sub, me, true, f.topic(), f.has_channel(), f.channel(), out);
      if (check.required(f.has_offset(), sub, "offset") && check.finite(sub, "offset", f.offset()))
        out.value = f.offset();
      return;
    }
    case Fault::kSensorNoise: {
      const SensorNoise& f = fault.sensor_noise();
      resolve_topic(check, sub, me, true, f.topic(), f.has_channel(), f.channel(), out);
      if (check.required(f.has_std(), sub, "std") && check.positive(sub, "std", f.std()) &&
          check.finite(sub, "std", f.std()))
        out.value = f.std();
      return;
    }
    case Fault::kCoilOpen:
    case Fault::kCoilShort: {
      const CoilFault& f = fault.has_coil_open() ? fault.coil_open() : fault.coil_short();
      resolve_coil(check, sub, f.has_coil(), f.coil(), out);
      return;
    }
    case Fault::kSupplySag:
      resolve_coil(check, sub, fault.supply_sag().has_coil(), fault.supply_sag().coil(), out);
      if (check.required(fault.supply_sag().has_fraction(), sub, "fraction") &&
          check.in_range(sub, "fraction", fault.supply_sag().fraction(), 0.0, 1.0))
        out.value = fault.supply_sag().fraction();
      return;
    case Fault::kCurrentLimit:
      resolve_coil(check, sub, fault.current_limit().has_coil(), fault.current_limit().coil(), out);
      if (check.required(fault.current_limit().has_limit_a(), sub, "limit_a") &&
          check.non_negative(sub, "limit_a", fault.current_limit().limit_a()) &&
          check.finite(sub, "limit_a", fault.current_limit().limit_a()))
        out.value = fault.current_limit().limit_a();
      return;
    case Fault::kTopicDelay:
      resolve_topic(check, sub, me, false, fault.topic_delay().topic(), false, 0, out);
      if (check.required(fault.topic_delay().has_samples(), sub, "samples") &&
          check.int_in_range(sub, "samples", fault.topic_delay().samples(), 1, kMaxDelaySamples))
        out.samples = fault.topic_delay().samples();
      return;
    case Fault::kTopicLoss:
      resolve_topic(check, sub, me, false, fault.topic_loss().topic(), false, 0, out);
      if (check.required(fault.topic_loss().has_probability(), sub, "probability") &&
          check.in_range(sub, "probability", fault.topic_loss().probability(), 0.0, 1.0))
        out.value = fault.topic_loss().probability();
      return;
    case Fault::kPause:
      if (check.required(fault.pause().has_wall_s(), sub, "wall_s") &&
          check.positive(sub, "wall_s", fault.pause().wall_s()) &&
          check.in_range(sub, "wall_s", fault.pause().wall_s(), 0.0, kMaxPauseS))
        out.value = fault.pause().wall_s();
      return;
    case Fault::kKill:
    case Fault::KIND_NOT_SET:
      return;
  }
}

}  // namespace

std::vector<ScheduledFault> resolve_faults(const Scenario& scenario, const ScenarioPlan& plan,
                                           DiagnosticSink& sink) {
  std::vector<ScheduledFault> resolved;
  FaultCheck check(sink);
  for (int i = 0; i < scenario.faults().fault_size(); ++i) {
    const Fault& fault = scenario.faults().fault(i);
    const std::string key = "faults.fault[" + std::to_string(i) + "]";
    ScheduledFault out;
    out.index = static_cast<std::size_t>(i);
    out.seed = derive_seed(scenario.seed(), "fault", out.index);
    bool ok = true;
    const ParticipantPlan* me = nullptr;
    if (check.required(fault.has_participant(), key, "participant")) {
      const std::size_t p = plan.index_of(fault.participant());
      if (p == plan.participants.size()) {
        check.error(join_path(key, "participant"),
                    "no participant '" + fault.participant() + "' in the scenario");
      } else if (plan.participants[p].executable == "maglev-rig-bridge") {
        check.error(join_path(key, "participant"),
                    "'" + fault.participant() +
                        "' is the physical rig's bridge: faults act on simulated participants");
      } else {
        me = &plan.participants[p];
        out.participant = me->name;
      }
    }
    ok = me != nullptr;
    if (const auto start =
            check.required(fault.has_start_s(), key, "start_s")
                ? whole_steps(check, key, "start_s", fault.start_s(), plan.base_step_ns)
                : std::nullopt) {
      if (*start >= plan.total_steps)
        check.error(join_path(key, "start_s"),
                    "expected a time within the run (" + format_number(scenario.duration_s()) +
                        " s), got " + format_number(fault.start_s()) + " s");
      out.start_step = static_cast<std::uint64_t>(*start);
    } else {
      ok = false;
    }
    if (fault.has_duration_s()) {
      if (const auto steps =
              whole_steps(check, key, "duration_s", fault.duration_s(), plan.base_step_ns)) {
        if (*steps < 1) check.error(join_path(key, "duration_s"), "expected a duration > 0");
        out.end_step = out.start_step + static_cast<std::uint64_t>(*steps);
      }
    }
    if (fault.kind_case() == Fault::KIND_NOT_SET) {
      std::string kinds;
      const auto* oneof = Fault::descriptor()->FindOneofByName("kind");
      for (int f = 0; f < oneof->field_count(); ++f)
        kinds += (f > 0 ? ", " : "") + oneof->field(f)->name();
      check.error(key, "the fault has no kind: expected one of " + kinds);
      ok = false;
    } else {
      out.kind = kind_of(fault.kind_case());
      if (me != nullptr) resolve_kind(check, key, fault, *me, out);
    }
    if (ok) resolved.push_back(std::move(out));
  }
  return resolved;
}

}  // namespace detail

std::vector<ScheduledFault> faults_of(const LoadedScenario& loaded, std::string_view participant) {
  std::vector<ScheduledFault> mine;
  for (const ScheduledFault& fault : loaded.faults)
    if (fault.participant == participant) mine.push_back(fault);
  return mine;
}

std::vector<FaultEvent> fault_events(const LoadedScenario& loaded) {
  std::vector<FaultEvent> events;
  const auto total = static_cast<std::uint64_t>(loaded.plan.total_steps);
  const auto time_of = [&](std::uint64_t step) {
    return static_cast<std::int64_t>(step) * loaded.plan.base_step_ns;
  };
  for (const ScheduledFault& fault : loaded.faults) {
    events.push_back({fault.start_step, time_of(fault.start_step), &fault, true});
    if (fault.end_step < total && fault.kind != FaultKind::kKill)
      events.push_back({fault.end_step, time_of(fault.end_step), &fault, false});
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const FaultEvent& a, const FaultEvent& b) { return a.step < b.step; });
  return events;
}

nlohmann::json fault_summary(const LoadedScenario& loaded, std::int64_t last_step) {
  nlohmann::json list = nlohmann::json::array();
  std::size_t reached = 0;
  const double step_s = static_cast<double>(loaded.plan.base_step_ns) * 1e-9;
  for (const ScheduledFault& fault : loaded.faults) {
    const bool began = static_cast<std::int64_t>(fault.start_step) <= last_step;
    reached += began ? 1 : 0;
    nlohmann::json entry = {{"kind", fault_kind_name(fault.kind)},
                            {"participant", fault.participant},
                            {"start_s", static_cast<double>(fault.start_step) * step_s},
                            {"detail", fault.describe()},
                            {"began", began}};
    if (fault.kind == FaultKind::kPause || fault.kind == FaultKind::kKill)
      entry["once"] = true;
    else if (fault.end_step != kToTheEnd)
      entry["end_s"] = static_cast<double>(fault.end_step) * step_s;
    list.push_back(std::move(entry));
  }
  if (list.empty()) return nlohmann::json();
  return {{"scheduled", list.size()}, {"began", reached}, {"list", list}};
}

}  // namespace maglev::scenario
