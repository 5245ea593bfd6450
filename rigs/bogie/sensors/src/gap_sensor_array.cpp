#include "maglev/sensors/gap_sensor_array.hpp"

#include <utility>

#include "maglev/bogie/signals.hpp"
#include "maglev/bogie/topics.hpp"
#include "maglev/core/rng.hpp"

namespace maglev::sensors {
namespace {

// GapSensor has no default constructor, so the array is built element by element.
template <std::size_t... I>
std::array<GapSensor, kPoles> make_sensors(const GapSensorArrayConfig& config,
                                           std::index_sequence<I...> /*poles*/) {
  return {GapSensor(config.sensors[I], derive_seed(config.seed, "gap", I))...};
}

}  // namespace

GapSensorArray::Ports GapSensorArray::declare_ports(PortList& ports) {
  return {ports.input<BogieTruth>(topics::kBogieTruth),
          ports.output<GapReadings>(topics::kBogieGaps)};
}

GapSensorArray::GapSensorArray(const GapSensorArrayConfig& config)
    : sensors_(make_sensors(config, std::make_index_sequence<kPoles>{})),
      port_(declare_ports(mutable_ports())) {}

// Reading of pole i at step k: sensor_i(Δz_i(t_k)), Δz_i from the plant's truth (Eq. 10).
void GapSensorArray::output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) {
  const BogieTruth& truth = in.get(port_.truth_in);
  const double period_s = ctx.period_s();
  GapReadings readings;
  for (std::size_t pole = 0; pole < kPoles; ++pole) {
    const GapSample reading = sensors_[pole].sample(truth.pole_gap_m[pole], period_s);
    readings.gap_m[pole] = reading.gap_m;
    readings.status[pole] = reading.status;
  }
  out.set(port_.gaps_out, readings);
}

}  // namespace maglev::sensors
