#pragma once
// The four pole gap sensors of the bogie as one component: reads the true pole gaps,
// publishes the measurements with status flags.

#include <array>
#include <cstdint>

#include "maglev/bogie/signals.hpp"
#include "maglev/core/component.hpp"
#include "maglev/sensors/gap_sensor.hpp"

namespace maglev::sensors {

struct GapSensorArrayConfig {
  std::array<GapSensorParameters, kPoles> sensors{};
  std::uint64_t seed = 0;  // stream seed; sensor i uses derive_seed(seed, "gap", i)
};

class GapSensorArray final : public Component {
 public:
  struct Ports {
    InputPort<BogieTruth> truth_in;
    OutputPort<GapReadings> gaps_out;
  };
  static Ports declare_ports(PortList& ports);
  explicit GapSensorArray(const GapSensorArrayConfig& config);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;

 private:
  std::array<GapSensor, kPoles> sensors_;
  Ports port_;
};

}  // namespace maglev::sensors
