#include "maglev/field_sensors/field_sensor_array.hpp"

#include <string>
#include <utility>

#include "maglev/core/rng.hpp"
#include "maglev/maggy/signals.hpp"
#include "maglev/maggy/topics.hpp"

namespace maglev::field_sensors {
namespace {

// FieldSensor has no default constructor, so the array is built element by element.
template <std::size_t... I>
std::array<FieldSensor, kFieldSensors> make_sensors(const FieldSensorArrayConfig& config,
                                                    std::index_sequence<I...> /*sensors*/) {
  return {FieldSensor(config.sensors[I], derive_seed(config.seed, "field", I))...};
}

}  // namespace

FieldSensorArray::Ports FieldSensorArray::declare_ports(PortList& ports) {
  return {ports.input<MagnetTruth>(topics::kMaggyTruth),
          ports.output<FieldReadings>(topics::kMaggyField)};
}

FieldSensorArray::FieldSensorArray(const FieldSensorArrayConfig& config)
    : sensors_(make_sensors(config, std::make_index_sequence<kFieldSensors>{})),
      port_(declare_ports(mutable_ports())) {}

// Reading of sensor s at step k: sensor_s(B(p_s, t_k)), B the plant's true field there.
void FieldSensorArray::output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) {
  const MagnetTruth& truth = in.get(port_.truth_in);
  if (truth.field_sensor_count > kFieldSensors)
    throw ModelError("field sensors: the plant reports " +
                     std::to_string(truth.field_sensor_count) + " sensors, at most " +
                     std::to_string(kFieldSensors) + " are supported");
  const double period_s = ctx.period_s();
  FieldReadings readings;
  readings.sensor_count = truth.field_sensor_count;
  for (std::size_t s = 0; s < truth.field_sensor_count; ++s) {
    const FieldSample reading = sensors_[s].sample(truth.field_t[s], period_s);
    readings.field_t[s] = reading.field_t;
    readings.status[s] = reading.status;
  }
  out.set(port_.field_out, readings);
}

}  // namespace maglev::field_sensors
