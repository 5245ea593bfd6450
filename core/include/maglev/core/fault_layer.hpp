#pragma once
// The faults a scenario schedules for one participant (fault.hpp), applied around its
// component: the component is stepped as always and its outputs are changed the way a faulty
// sensor or link would change them; coil faults reach the model through CoilFaultTarget. Both
// the fused runner and a participant's own process build it (services/scenario), so a fault
// changes a distributed run exactly as it changes a fused one.

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "maglev/core/coil_condition.hpp"
#include "maglev/core/component.hpp"
#include "maglev/core/fault.hpp"
#include "maglev/core/reading_channels.hpp"
#include "maglev/core/rng.hpp"

namespace maglev {

struct FaultHooks {
  // The reading channels of a signal type, nullptr when its rig registered none.
  std::function<const ReadingChannels*(SignalTypeId)> readings;
  // A kill fault at its step: a participant's own process dies here; the fused runner throws.
  std::function<void(const ScheduledFault&)> kill;
};

// A fault the component cannot take, with the fault's place in the scenario's faults block.
class FaultRejected : public std::invalid_argument {
 public:
  FaultRejected(std::size_t index, const std::string& what)
      : std::invalid_argument(what), index_(index) {}
  std::size_t index() const { return index_; }

 private:
  std::size_t index_;
};

class FaultLayer final : public Component {
 public:
  // Throws FaultRejected naming the fault when the component cannot take it (a coil
  // fault on a component without coils, a sensor fault on an output without readings).
  FaultLayer(std::unique_ptr<Component> inner, std::vector<ScheduledFault> faults,
             FaultHooks hooks);

  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  void advance(const StepContext& ctx, const InputFrame& in) override { inner_->advance(ctx, in); }
  const Component& inner() const { return *inner_; }

 private:
  struct ActiveFault {
    ScheduledFault fault;
    std::size_t output = 0;  // sensor and topic faults: the output port
    const ReadingChannels* readings = nullptr;
    Random random;
    bool begun = false;  // its first communication point has passed
    Signal held;         // sensor stuck: the reading at that point
  };
  struct OutputState {
    Signal last_published;
    bool published = false;
    std::vector<Signal> history;  // topic delay: newest last
    std::size_t history_limit = 0;
  };

  void set_coil_conditions(std::uint64_t step);
  void apply(ActiveFault& active, Signal& value, OutputState& state);
  using ChannelEdit = std::function<void(std::span<double>, std::uint32_t&)>;
  // Calls edit on channel `channel` of `value`, or on every channel when there is none.
  static void for_channels(const ReadingChannels& readings, std::optional<std::size_t> channel,
                           Signal& value, const ChannelEdit& edit);
  // The fault's channel(s) of `value` take `held`'s values (none: they keep their own), and
  // `flags` in their status.
  static void hold_channels(const ActiveFault& active, const Signal* held, Signal& value,
                            std::uint32_t flags);

  std::unique_ptr<Component> inner_;
  FaultHooks hooks_;
  std::vector<ActiveFault> faults_;
  std::vector<OutputState> outputs_;
  CoilFaultTarget* coils_ = nullptr;
  std::vector<Signal> buffer_;
  std::vector<std::uint8_t> written_;
};

}  // namespace maglev
