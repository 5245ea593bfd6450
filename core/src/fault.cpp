#include "maglev/core/fault.hpp"

namespace maglev {

std::string_view fault_kind_name(FaultKind kind) {
  switch (kind) {
    case FaultKind::kSensorStuck:
      return "sensor_stuck";
    case FaultKind::kSensorDropout:
      return "sensor_dropout";
    case FaultKind::kSensorBias:
      return "sensor_bias";
    case FaultKind::kSensorNoise:
      return "sensor_noise";
    case FaultKind::kCoilOpen:
      return "coil_open";
    case FaultKind::kCoilShort:
      return "coil_short";
    case FaultKind::kSupplySag:
      return "supply_sag";
    case FaultKind::kCurrentLimit:
      return "current_limit";
    case FaultKind::kTopicDelay:
      return "topic_delay";
    case FaultKind::kTopicLoss:
      return "topic_loss";
    case FaultKind::kPause:
      return "pause";
    case FaultKind::kKill:
      return "kill";
  }
  return "unknown";
}

std::string ScheduledFault::describe() const {
  std::string text = std::string(fault_kind_name(kind)) + " on " + participant;
  const std::string which = channel ? " " + std::to_string(*channel) : std::string(" (all)");
  const auto number = [](double x) {
    std::string s = std::to_string(x);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  switch (kind) {
    case FaultKind::kSensorStuck:
    case FaultKind::kSensorDropout:
      return text + ": " + topic + " channel" + which;
    case FaultKind::kSensorBias:
      return text + ": " + topic + " channel" + which + " offset " + number(value);
    case FaultKind::kSensorNoise:
      return text + ": " + topic + " channel" + which + " noise std " + number(value);
    case FaultKind::kCoilOpen:
    case FaultKind::kCoilShort:
      return text + ": coil" + which;
    case FaultKind::kSupplySag:
      return text + ": coil" + which + " supply x" + number(value);
    case FaultKind::kCurrentLimit:
      return text + ": coil" + which + " limit " + number(value) + " A";
    case FaultKind::kTopicDelay:
      return text + ": " + topic + " " + std::to_string(samples) + " samples late";
    case FaultKind::kTopicLoss:
      return text + ": " + topic + " loses samples with p = " + number(value);
    case FaultKind::kPause:
      return text + ": " + number(value) + " s of wall time";
    case FaultKind::kKill:
      return text;
  }
  return text;
}

}  // namespace maglev
