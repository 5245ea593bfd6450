#pragma once
// A component's ports: what it reads and writes, each bound to a topic. They live apart from
// the model so that a component can list them from its configuration alone: a scenario's plan
// (topics, producers, consumers) never builds a model, which may read files or design a
// controller. The pattern, with one function as the only source of a component's ports:
//
//   struct Ports { InputPort<CoilState> current; OutputPort<BallTruth> truth; };
//   static Ports declare_ports(PortList& ports);          // ports.input<…>(…), ports.output<…>(…)
//   Plant(…) : port_(declare_ports(mutable_ports())) {}   // the component's own handles
//   list_ports(&Plant::declare_ports)                      // the same ports, no model built

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "maglev/core/signal.hpp"

namespace maglev {

enum class Feedthrough { kDirect, kNone };

struct PortDecl {
  std::string topic;                               // the DDS topic this port is bound to
  SignalTypeId signal_type = nullptr;              // what its samples are
  Feedthrough feedthrough = Feedthrough::kDirect;  // inputs only
};

template <class T>
struct InputPort {
  std::size_t index;
};

template <class T>
struct OutputPort {
  std::size_t index;
};

class PortList {
 public:
  template <class T>
  InputPort<T> input(std::string topic, Feedthrough feedthrough = Feedthrough::kDirect) {
    inputs_.push_back({std::move(topic), signal_type<T>(), feedthrough});
    return {inputs_.size() - 1};
  }
  template <class T>
  OutputPort<T> output(std::string topic) {
    outputs_.push_back({std::move(topic), signal_type<T>(), Feedthrough::kDirect});
    return {outputs_.size() - 1};
  }
  // An output whose signal type is known only at run time (a replayed topic). Returns its index.
  std::size_t output_of_type(std::string topic, SignalTypeId type) {
    outputs_.push_back({std::move(topic), type, Feedthrough::kDirect});
    return outputs_.size() - 1;
  }

  const std::vector<PortDecl>& inputs() const { return inputs_; }
  const std::vector<PortDecl>& outputs() const { return outputs_; }

  // Binds every port on topic `from` to topic `to` instead (the scenario's remap: ports are
  // bound to topics outside the model). A `from` ending in '/' is a prefix: "ball/" -> "left/"
  // rebinds "ball/truth" to "left/truth". Returns how many ports it rebound.
  std::size_t remap_topic(std::string_view from, const std::string& to) {
    const bool prefix = !from.empty() && from.back() == '/';
    std::size_t rebound = 0;
    for (auto* ports : {&inputs_, &outputs_})
      for (PortDecl& port : *ports)
        if (port.topic == from) {
          port.topic = to;
          ++rebound;
        } else if (prefix && port.topic.starts_with(from)) {
          port.topic = to + port.topic.substr(from.size());
          ++rebound;
        }
    return rebound;
  }

 private:
  std::vector<PortDecl> inputs_;
  std::vector<PortDecl> outputs_;
};

// The ports a component's `declare_ports(PortList&, args…)` declares, without the component.
template <class Declare, class... Args>
PortList list_ports(Declare declare, Args&&... args) {
  PortList ports;
  declare(ports, std::forward<Args>(args)...);
  return ports;
}

}  // namespace maglev
