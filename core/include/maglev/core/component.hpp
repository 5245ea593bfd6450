#pragma once
// A component is a pure model with declared input and output ports and explicit stepping,
// after Drake's systems framework and the FMI co-simulation interface. It never sees DDS:
// the runtime (services/runtime) or the fused runner hosts it.
//
// Stepping contract, at each of the component's communication points k (multiples of its
// period, in base steps):
//   1. output(ctx, in, out)  - `in` holds the direct-feedthrough inputs at step k; every
//                              output port must be set.
//   2. advance(ctx, in)      - `in` holds every input at step k; advance the state over
//                              [t_k, t_k + period).
// An input at step k is the producer's sample from its latest communication point <= k.
// A component whose outputs do not depend on an input at the same step (a plant: y_k = g(x_k))
// declares that input Feedthrough::kNone, which is what breaks the loop within a step.

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "maglev/core/ports.hpp"
#include "maglev/core/signal.hpp"

namespace maglev {

struct StepContext {
  std::uint64_t step = 0;      // base-step index k
  std::int64_t time_ns = 0;    // t_k
  std::int64_t period_ns = 0;  // the component's period (its step length)
  double time_s() const { return static_cast<double>(time_ns) * 1e-9; }
  double period_s() const { return static_cast<double>(period_ns) * 1e-9; }
};

// Thrown by a model when its inputs or state leave the region where it is valid (a bogie
// touching the rail, a NaN command). The host stops the run and reports the message.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InputFrame {
 public:
  explicit InputFrame(std::span<const Signal* const> values) : values_(values) {}
  template <class T>
  const T& get(InputPort<T> port) const {
    if (port.index >= values_.size() || values_[port.index] == nullptr)
      throw std::logic_error("input port " + std::to_string(port.index) +
                             " is not available in this phase (declared Feedthrough::kNone?)");
    return values_[port.index]->template get<T>();
  }

 private:
  std::span<const Signal* const> values_;
};

class OutputFrame {
 public:
  OutputFrame(std::span<Signal> values, std::span<std::uint8_t> written)
      : values_(values), written_(written) {}
  template <class T>
  void set(OutputPort<T> port, const T& value) {
    values_[port.index] = value;
    written_[port.index] = 1;
  }
  // For ports whose signal type is chosen at run time (declare_output_of_type).
  void set_value(std::size_t index, const Signal& value) {
    if (index >= values_.size()) throw std::out_of_range("no output port " + std::to_string(index));
    values_[index] = value;
    written_[index] = 1;
  }

 private:
  std::span<Signal> values_;
  std::span<std::uint8_t> written_;
};

class Component {
 public:
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::vector<PortDecl>& inputs() const { return ports_.inputs(); }
  const std::vector<PortDecl>& outputs() const { return ports_.outputs(); }
  const PortList& ports() const { return ports_; }

  // The scenario's remap (PortList::remap_topic). Returns how many ports it rebound.
  std::size_t remap_topic(std::string_view from, const std::string& to) {
    return ports_.remap_topic(from, to);
  }

  virtual void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) = 0;
  virtual void advance(const StepContext& /*ctx*/, const InputFrame& /*in*/) {}

 protected:
  Component() = default;

  // Where a component's declare_ports(PortList&, …) puts its ports (see ports.hpp).
  PortList& mutable_ports() { return ports_; }

  template <class T>
  InputPort<T> declare_input(std::string topic, Feedthrough feedthrough = Feedthrough::kDirect) {
    return ports_.input<T>(std::move(topic), feedthrough);
  }
  template <class T>
  OutputPort<T> declare_output(std::string topic) {
    return ports_.output<T>(std::move(topic));
  }
  // An output whose signal type is known only at run time (a replayed topic); set it with
  // OutputFrame::set_value. Returns its index.
  std::size_t declare_output_of_type(std::string topic, SignalTypeId type) {
    return ports_.output_of_type(std::move(topic), type);
  }

 private:
  PortList ports_;
};

}  // namespace maglev
