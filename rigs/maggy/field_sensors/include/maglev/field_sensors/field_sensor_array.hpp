#pragma once
// The rig's 3-axis field sensors (up to maglev::kFieldSensors) as one component: reads the
// true field at the sensor positions from the plant's MagnetTruth (every source: base
// magnets, solenoids, the levitating magnet) and publishes FieldReadings with status flags.

#include <array>
#include <cstdint>

#include "maglev/core/component.hpp"
#include "maglev/field_sensors/field_sensor.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::field_sensors {

struct FieldSensorArrayConfig {
  std::array<FieldSensorParameters, kFieldSensors> sensors{};
  std::uint64_t seed = 0;  // stream seed; sensor i uses derive_seed(seed, "field", i)
};

// Input MagnetTruth on maggy/truth (direct feedthrough); output FieldReadings on maggy/field.
// sensor_count follows the truth's field_sensor_count; only those sensors draw.
class FieldSensorArray final : public Component {
 public:
  struct Ports {
    InputPort<MagnetTruth> truth_in;
    OutputPort<FieldReadings> field_out;
  };
  static Ports declare_ports(PortList& ports);
  explicit FieldSensorArray(const FieldSensorArrayConfig& config);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;

 private:
  std::array<FieldSensor, kFieldSensors> sensors_;
  Ports port_;
};

}  // namespace maglev::field_sensors
