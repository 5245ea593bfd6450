#pragma once
// A ParticipantKind from typed functions of the kind's own configuration message:
//   registry.add_kind(make_kind<BallPlant>("ball_plant", "maglev-plant",
//       [](const BallPlant& config, const KindContext& context) { return list_ports(…); },
//       [](const BallPlant& config, const KindContext& context) { return std::make_unique<…>(…); },
//       check_ball_plant));
// The ports function and the component's constructor share the component's declare_ports
// (core/ports.hpp), so the two cannot disagree.

#include <stdexcept>
#include <string>

#include "maglev/registry/registry.hpp"

namespace maglev::registry {

template <class Config>
const Config& config_as(const google::protobuf::Message& message, const std::string& kind) {
  if (message.GetDescriptor() != Config::descriptor())
    throw std::logic_error("participant kind '" + kind + "' got a " +
                           message.GetDescriptor()->full_name() + ", not a " +
                           Config::descriptor()->full_name());
  return static_cast<const Config&>(message);
}

// The ports function of a kind whose ports do not depend on its configuration.
template <class Declare>
auto fixed_ports(Declare declare) {
  return [declare](const auto& /*config*/, const KindContext& /*context*/) {
    return list_ports(declare);
  };
}

template <class Config, class Ports, class Make>
ParticipantKind make_kind(std::string name, std::string executable, Ports ports, Make make,
                          void (*check)(const Config&, const KindContext&,
                                        ConfigCheck&) = nullptr) {
  ParticipantKind kind;
  kind.name = name;
  kind.executable = std::move(executable);
  kind.ports = [name, ports](const google::protobuf::Message& config, const KindContext& context) {
    return PortList(ports(config_as<Config>(config, name), context));
  };
  kind.make = [name, make](const google::protobuf::Message& config, const KindContext& context) {
    return std::unique_ptr<Component>(make(config_as<Config>(config, name), context));
  };
  if (check != nullptr)
    kind.check = [name, check](const google::protobuf::Message& config, const KindContext& context,
                               ConfigCheck& checker) {
      check(config_as<Config>(config, name), context, checker);
    };
  return kind;
}

}  // namespace maglev::registry
