// Maggy's signals on DDS: field mappings to the types of idl/maglev_maggy.idl.
#include <algorithm>
#include <array>

#include "maglev/maggy/signals.hpp"
#include "maglev/registry/registry.hpp"
#include "maglev/registry/typed_codec.hpp"
#include "maglev_maggy.h"
#include "maglev_maggyPubSubTypes.h"

namespace maglev::rigs::maggy_rig {
namespace {
namespace idl = maglev::maggy;

template <class To, class From, std::size_t N>
std::array<To, N> copy_array(const std::array<From, N>& from) {
  std::array<To, N> to{};
  std::copy(from.begin(), from.end(), to.begin());
  return to;
}

// Sensor-major flat arrays of 3-vectors: [s0.x, s0.y, s0.z, s1.x, …].
template <std::size_t N>
std::array<double, 3 * N> flatten3(const std::array<Vec3, N>& vectors) {
  std::array<double, 3 * N> flat{};
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t axis = 0; axis < 3; ++axis) flat[3 * i + axis] = vectors[i][axis];
  return flat;
}
template <std::size_t N>
std::array<Vec3, N> unflatten3(const std::array<double, 3 * N>& flat) {
  std::array<Vec3, N> vectors{};
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t axis = 0; axis < 3; ++axis) vectors[i][axis] = flat[3 * i + axis];
  return vectors;
}
template <std::size_t Offset>
Vec3 slice3(const std::array<double, 12>& state) {
  return {state[Offset], state[Offset + 1], state[Offset + 2]};
}

void to_idl(const MagnetTruth& s, idl::MagnetState& d) {
  d.position_m(slice3<0>(s.state));
  d.euler_rad(slice3<3>(s.state));
  d.velocity_m_s(slice3<6>(s.state));
  d.euler_rate_rad_s(slice3<9>(s.state));
  d.force_n(s.force_n);
  d.torque_nm(s.torque_nm);
  d.solenoid_current_a(s.solenoid_current_a);
  d.field_t(flatten3(s.field_t));
  d.field_sensor_count(s.field_sensor_count);
}
void from_idl(const idl::MagnetState& d, MagnetTruth& s) {
  const std::array<const std::array<double, 3>*, 4> parts = {
      &d.position_m(), &d.euler_rad(), &d.velocity_m_s(), &d.euler_rate_rad_s()};
  for (std::size_t p = 0; p < parts.size(); ++p)
    for (std::size_t i = 0; i < 3; ++i) s.state[3 * p + i] = (*parts[p])[i];
  s.force_n = d.force_n();
  s.torque_nm = d.torque_nm();
  s.solenoid_current_a = d.solenoid_current_a();
  s.field_t = unflatten3<kFieldSensors>(d.field_t());
  s.field_sensor_count = d.field_sensor_count();
}

void to_idl(const FieldReadings& s, idl::FieldMeasurement& d) {
  d.field_t(flatten3(s.field_t));
  d.status(copy_array<std::uint32_t>(s.status));
  d.sensor_count(s.sensor_count);
}
void from_idl(const idl::FieldMeasurement& d, FieldReadings& s) {
  s.field_t = unflatten3<kFieldSensors>(d.field_t());
  s.status = copy_array<std::uint32_t>(d.status());
  s.sensor_count = d.sensor_count();
}

void to_idl(const FieldPrediction& s, idl::FieldPrediction& d) {
  d.predicted_t(flatten3(s.predicted_t));
  d.residual_t(flatten3(s.residual_t));
  d.status(copy_array<std::uint32_t>(s.status));
  d.sensor_count(s.sensor_count);
  d.flags(s.flags);
  d.position_m(s.position_m);
  d.euler_rad(s.euler_rad);
}
void from_idl(const idl::FieldPrediction& d, FieldPrediction& s) {
  s.predicted_t = unflatten3<kFieldSensors>(d.predicted_t());
  s.residual_t = unflatten3<kFieldSensors>(d.residual_t());
  s.status = copy_array<std::uint32_t>(d.status());
  s.sensor_count = d.sensor_count();
  s.flags = d.flags();
  s.position_m = d.position_m();
  s.euler_rad = d.euler_rad();
}

void to_idl(const PwmDuties& s, idl::PwmCommand& d) {
  d.duty(s.duty);
  d.status(s.status);
}
void from_idl(const idl::PwmCommand& d, PwmDuties& s) {
  s.duty = d.duty();
  s.status = d.status();
}

void to_idl(const SolenoidCurrents& s, idl::SolenoidCurrent& d) {
  d.current_a(s.current_a);
  d.voltage_v(s.voltage_v);
  d.power_w(s.power_w);
  d.status(copy_array<std::uint32_t>(s.status));
}
void from_idl(const idl::SolenoidCurrent& d, SolenoidCurrents& s) {
  s.current_a = d.current_a();
  s.voltage_v = d.voltage_v();
  s.power_w = d.power_w();
  s.status = copy_array<std::uint32_t>(d.status());
}

}  // namespace

void register_codecs(registry::Registry& registry) {
  using registry::make_typed_codec;
  constexpr const char* kFile = "maglev_maggy.idl";
  registry.add_codec(make_typed_codec<MagnetTruth, idl::MagnetState, idl::MagnetStatePubSubType>(
      "maglev::maggy::MagnetState", kFile, to_idl, from_idl));
  registry.add_codec(
      make_typed_codec<FieldReadings, idl::FieldMeasurement, idl::FieldMeasurementPubSubType>(
          "maglev::maggy::FieldMeasurement", kFile, to_idl, from_idl));
  registry.add_codec(
      make_typed_codec<FieldPrediction, idl::FieldPrediction, idl::FieldPredictionPubSubType>(
          "maglev::maggy::FieldPrediction", kFile, to_idl, from_idl));
  registry.add_codec(make_typed_codec<PwmDuties, idl::PwmCommand, idl::PwmCommandPubSubType>(
      "maglev::maggy::PwmCommand", kFile, to_idl, from_idl));
  registry.add_codec(
      make_typed_codec<SolenoidCurrents, idl::SolenoidCurrent, idl::SolenoidCurrentPubSubType>(
          "maglev::maggy::SolenoidCurrent", kFile, to_idl, from_idl));
}

}  // namespace maglev::rigs::maggy_rig
