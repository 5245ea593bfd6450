#include "maglev/core/fault_layer.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "maglev/core/coil_condition.hpp"

namespace maglev {
namespace {

bool is_sensor_fault(FaultKind kind) {
  return kind == FaultKind::kSensorStuck || kind == FaultKind::kSensorDropout ||
         kind == FaultKind::kSensorBias || kind == FaultKind::kSensorNoise;
}
bool is_coil_fault(FaultKind kind) {
  return kind == FaultKind::kCoilOpen || kind == FaultKind::kCoilShort ||
         kind == FaultKind::kSupplySag || kind == FaultKind::kCurrentLimit;
}
bool is_topic_fault(FaultKind kind) {
  return kind == FaultKind::kTopicDelay || kind == FaultKind::kTopicLoss;
}

}  // namespace

FaultLayer::FaultLayer(std::unique_ptr<Component> inner, std::vector<ScheduledFault> faults,
                       FaultHooks hooks)
    : inner_(std::move(inner)), hooks_(std::move(hooks)) {
  mutable_ports() = inner_->ports();
  outputs_.resize(outputs().size());
  buffer_.resize(outputs().size());
  written_.resize(outputs().size());
  for (ScheduledFault& fault : faults) {
    const auto reject = [&](const std::string& why) {
      throw FaultRejected(fault.index, fault.describe() + ": " + why);
    };
    ActiveFault active{fault, 0, nullptr, Random(fault.seed), false, {}};
    if (is_sensor_fault(fault.kind) || is_topic_fault(fault.kind)) {
      const auto& ports = outputs();
      const auto found = std::find_if(ports.begin(), ports.end(),
                                      [&](const PortDecl& p) { return p.topic == fault.topic; });
      if (found == ports.end()) reject("the participant publishes no topic '" + fault.topic + "'");
      active.output = static_cast<std::size_t>(found - ports.begin());
      active.readings = hooks_.readings ? hooks_.readings(found->signal_type) : nullptr;
      if (is_sensor_fault(fault.kind) && active.readings == nullptr)
        reject(std::string(signal_name(found->signal_type)) + " on '" + fault.topic +
               "' holds no sensor readings");
      if (active.readings != nullptr && fault.channel &&
          *fault.channel >= active.readings->max_channels)
        reject("no channel " + std::to_string(*fault.channel) + ": expected 0.." +
               std::to_string(active.readings->max_channels - 1));
      if (fault.kind == FaultKind::kTopicDelay)
        outputs_[active.output].history_limit =
            std::max<std::size_t>(outputs_[active.output].history_limit, fault.samples + 1);
    }
    if (is_coil_fault(fault.kind)) {
      coils_ = dynamic_cast<CoilFaultTarget*>(inner_.get());
      if (coils_ == nullptr) reject("the participant drives no coils (expected an amplifier)");
      if (fault.channel && *fault.channel >= coils_->coil_count())
        reject("no coil " + std::to_string(*fault.channel) + ": expected 0.." +
               std::to_string(coils_->coil_count() - 1));
    }
    faults_.push_back(std::move(active));
  }
}

// Every coil's condition at this step: the active coil faults combined.
void FaultLayer::set_coil_conditions(std::uint64_t step) {
  for (std::size_t coil = 0; coil < coils_->coil_count(); ++coil) {
    CoilCondition condition;
    for (const ActiveFault& active : faults_) {
      const ScheduledFault& f = active.fault;
      if (!is_coil_fault(f.kind) || !f.active_at(step) || (f.channel && *f.channel != coil))
        continue;
      if (f.kind == FaultKind::kCoilOpen) condition.open = true;
      if (f.kind == FaultKind::kCoilShort) condition.shorted = true;
      if (f.kind == FaultKind::kSupplySag) condition.supply_scale *= f.value;
      if (f.kind == FaultKind::kCurrentLimit)
        condition.current_limit_a = std::min(condition.current_limit_a, f.value);
    }
    coils_->set_coil_condition(coil, condition);
  }
}

void FaultLayer::for_channels(const ReadingChannels& readings, std::optional<std::size_t> channel,
                              Signal& value, const ChannelEdit& edit) {
  const std::size_t count = readings.count(value);
  for (std::size_t c = 0; c < count; ++c)
    if (!channel || *channel == c) readings.edit(value, c, edit);
}

void FaultLayer::hold_channels(const ActiveFault& active, const Signal* held, Signal& value,
                               std::uint32_t flags) {
  const ReadingChannels& readings = *active.readings;
  Signal source = held != nullptr ? *held : Signal{};
  const std::size_t held_count = held != nullptr ? readings.count(source) : 0;
  const std::size_t count = readings.count(value);
  for (std::size_t c = 0; c < count; ++c) {
    if (active.fault.channel && *active.fault.channel != c) continue;
    readings.edit(value, c, [&](std::span<double> values, std::uint32_t& status) {
      if (c < held_count)
        readings.edit(source, c, [&](std::span<double> from, std::uint32_t&) {
          std::copy(from.begin(), from.end(), values.begin());
        });
      status |= flags;
    });
  }
}

void FaultLayer::apply(ActiveFault& active, Signal& value, OutputState& state) {
  const ScheduledFault& fault = active.fault;
  switch (fault.kind) {
    case FaultKind::kSensorStuck:
      // Held: the channel's values of the reading at the fault's first point; its flags stay
      // what the sensor reports (a stuck sensor does not say so).
      if (!std::exchange(active.begun, true)) active.held = value;
      hold_channels(active, &active.held, value, 0);
      return;
    case FaultKind::kSensorDropout:
      // What a real dropout gives: the last value published, flagged.
      hold_channels(active, state.published ? &state.last_published : nullptr, value,
                    active.readings->dropout_flag);
      return;
    case FaultKind::kSensorBias:
      for_channels(*active.readings, fault.channel, value,
                   [&](std::span<double> values, std::uint32_t&) {
                     for (double& v : values) v += fault.value;
                   });
      return;
    case FaultKind::kSensorNoise:
      for_channels(*active.readings, fault.channel, value,
                   [&](std::span<double> values, std::uint32_t&) {
                     for (double& v : values) v += fault.value * active.random.normal();
                   });
      return;
    case FaultKind::kTopicDelay: {
      // history holds this point's value last; the one `samples` points back, or the oldest.
      const std::size_t back = std::min<std::size_t>(fault.samples, state.history.size() - 1);
      value = state.history[state.history.size() - 1 - back];
      return;
    }
    case FaultKind::kTopicLoss:
      if (active.random.uniform() >= fault.value || !state.published) return;
      value = state.last_published;
      if (active.readings != nullptr) {
        const std::uint32_t flag = active.readings->dropout_flag;
        for_channels(*active.readings, std::nullopt, value,
                     [&](std::span<double>, std::uint32_t& status) { status |= flag; });
      }
      return;
    default:
      return;
  }
}

void FaultLayer::output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) {
  for (ActiveFault& active : faults_) {
    const ScheduledFault& fault = active.fault;
    if (!fault.active_at(ctx.step)) continue;
    if (fault.kind == FaultKind::kPause && !std::exchange(active.begun, true))
      std::this_thread::sleep_for(std::chrono::duration<double>(fault.value));
    if (fault.kind == FaultKind::kKill && hooks_.kill) hooks_.kill(fault);
  }
  if (coils_ != nullptr) set_coil_conditions(ctx.step);

  std::fill(written_.begin(), written_.end(), 0);
  OutputFrame inner_out(buffer_, written_);
  inner_->output(ctx, in, inner_out);
  for (std::size_t i = 0; i < buffer_.size(); ++i) {
    if (written_[i] == 0) continue;
    OutputState& state = outputs_[i];
    Signal value = buffer_[i];
    // Sensor faults change the reading, a dropout last (it holds what was sent, whatever the
    // others do); the link's (delay, loss) then change what is sent.
    for (const bool dropouts : {false, true})
      for (ActiveFault& active : faults_)
        if (is_sensor_fault(active.fault.kind) && active.output == i &&
            active.fault.active_at(ctx.step) &&
            (active.fault.kind == FaultKind::kSensorDropout) == dropouts)
          apply(active, value, state);
    if (state.history_limit > 0) {
      state.history.push_back(value);
      if (state.history.size() > state.history_limit) state.history.erase(state.history.begin());
    }
    for (ActiveFault& active : faults_)
      if (is_topic_fault(active.fault.kind) && active.output == i &&
          active.fault.active_at(ctx.step))
        apply(active, value, state);
    state.last_published = value;
    state.published = true;
    out.set_value(i, value);
  }
}

}  // namespace maglev
