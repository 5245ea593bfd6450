#include "maglev/runtime/signal_codec.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "maglev_bogie.h"
#include "maglev_bogiePubSubTypes.h"
#include "maglev_maggy.h"
#include "maglev_maggyPubSubTypes.h"

namespace maglev::runtime {
namespace {

template <class IdlT>
void set_stamp(IdlT& sample, const Stamp& stamp) {
  sample.stamp().run_id(stamp.run_id);
  sample.stamp().step(stamp.step);
  sample.stamp().sim_time_ns(stamp.sim_time_ns);
}

template <class IdlT>
Stamp get_stamp(const IdlT& sample) {
  return Stamp{sample.stamp().run_id(), sample.stamp().step(), sample.stamp().sim_time_ns()};
}

template <class To, class From, std::size_t N>
std::array<To, N> copy_array(const std::array<From, N>& from) {
  std::array<To, N> to{};
  std::copy(from.begin(), from.end(), to.begin());
  return to;
}

// ---- per-signal field mapping

void to_idl(const BogieTruth& s, bogie::PlantState& d) {
  d.z_m(s.z_m);
  d.alpha_rad(s.alpha_rad);
  d.beta_rad(s.beta_rad);
  d.z_rate_m_s(s.z_rate_m_s);
  d.alpha_rate_rad_s(s.alpha_rate_rad_s);
  d.beta_rate_rad_s(s.beta_rate_rad_s);
  d.pole_gap_m(s.pole_gap_m);
  d.pole_force_n(s.pole_force_n);
  d.coil_force_n(s.coil_force_n);
  d.disturbance().force_z_n(s.disturbance.force_z_n);
  d.disturbance().torque_alpha_nm(s.disturbance.torque_alpha_nm);
  d.disturbance().torque_beta_nm(s.disturbance.torque_beta_nm);
  d.disturbance().pole_load_n(s.disturbance.pole_load_n);
}
void from_idl(const bogie::PlantState& d, BogieTruth& s) {
  s.z_m = d.z_m();
  s.alpha_rad = d.alpha_rad();
  s.beta_rad = d.beta_rad();
  s.z_rate_m_s = d.z_rate_m_s();
  s.alpha_rate_rad_s = d.alpha_rate_rad_s();
  s.beta_rate_rad_s = d.beta_rate_rad_s();
  s.pole_gap_m = d.pole_gap_m();
  s.pole_force_n = d.pole_force_n();
  s.coil_force_n = d.coil_force_n();
  s.disturbance.force_z_n = d.disturbance().force_z_n();
  s.disturbance.torque_alpha_nm = d.disturbance().torque_alpha_nm();
  s.disturbance.torque_beta_nm = d.disturbance().torque_beta_nm();
  s.disturbance.pole_load_n = d.disturbance().pole_load_n();
}

void to_idl(const GapReadings& s, bogie::GapMeasurement& d) {
  d.gap_m(s.gap_m);
  d.status(copy_array<std::uint32_t>(s.status));
}
void from_idl(const bogie::GapMeasurement& d, GapReadings& s) {
  s.gap_m = d.gap_m();
  s.status = copy_array<std::uint32_t>(d.status());
}

void to_idl(const CoilVoltages& s, bogie::CoilCommand& d) {
  d.voltage_v(s.voltage_v);
}
void from_idl(const bogie::CoilCommand& d, CoilVoltages& s) {
  s.voltage_v = d.voltage_v();
}

void to_idl(const CoilCurrents& s, bogie::CoilCurrent& d) {
  d.current_a(s.current_a);
  d.voltage_v(s.voltage_v);
  d.status(copy_array<std::uint32_t>(s.status));
}
void from_idl(const bogie::CoilCurrent& d, CoilCurrents& s) {
  s.current_a = d.current_a();
  s.voltage_v = d.voltage_v();
  s.status = copy_array<std::uint32_t>(d.status());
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

void to_idl(const MagnetTruth& s, maggy::MagnetState& d) {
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
void from_idl(const maggy::MagnetState& d, MagnetTruth& s) {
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

void to_idl(const FieldReadings& s, maggy::FieldMeasurement& d) {
  d.field_t(flatten3(s.field_t));
  d.status(copy_array<std::uint32_t>(s.status));
  d.sensor_count(s.sensor_count);
}
void from_idl(const maggy::FieldMeasurement& d, FieldReadings& s) {
  s.field_t = unflatten3<kFieldSensors>(d.field_t());
  s.status = copy_array<std::uint32_t>(d.status());
  s.sensor_count = d.sensor_count();
}

void to_idl(const PwmDuties& s, maggy::PwmCommand& d) {
  d.duty(s.duty);
  d.status(s.status);
}
void from_idl(const maggy::PwmCommand& d, PwmDuties& s) {
  s.duty = d.duty();
  s.status = d.status();
}

void to_idl(const SolenoidCurrents& s, maggy::SolenoidCurrent& d) {
  d.current_a(s.current_a);
  d.voltage_v(s.voltage_v);
  d.power_w(s.power_w);
  d.status(copy_array<std::uint32_t>(s.status));
}
void from_idl(const maggy::SolenoidCurrent& d, SolenoidCurrents& s) {
  s.current_a = d.current_a();
  s.voltage_v = d.voltage_v();
  s.power_w = d.power_w();
  s.status = copy_array<std::uint32_t>(d.status());
}

template <class SignalT, class IdlT, class PubSubT>
class TypedCodec final : public SignalCodec {
 public:
  TypedCodec(std::string_view type_name, std::string_view idl_file)
      : type_name_(type_name), idl_file_(idl_file) {}
  std::size_t signal_index() const override { return kSignalIndex<SignalT>; }
  std::string_view idl_type_name() const override { return type_name_; }
  std::string_view idl_file() const override { return idl_file_; }
  eprosima::fastdds::dds::TypeSupport make_type_support() const override {
    // TypeSupport owns the pointer it is given (the Fast DDS API offers no other form).
    return eprosima::fastdds::dds::TypeSupport(std::make_unique<PubSubT>().release());
  }
  std::shared_ptr<void> make_sample() const override { return std::make_shared<IdlT>(); }
  void encode(const Stamp& stamp, const Signal& value, void* sample) const override {
    auto& typed = *static_cast<IdlT*>(sample);
    set_stamp(typed, stamp);
    to_idl(std::get<SignalT>(value), typed);
  }
  Stamp decode(const void* sample, Signal& value) const override {
    const auto& typed = *static_cast<const IdlT*>(sample);
    SignalT decoded;
    from_idl(typed, decoded);
    value = decoded;
    return get_stamp(typed);
  }
  void serialize(const void* sample, std::vector<std::uint8_t>& bytes) const override {
    PubSubT type;
    const std::uint32_t max_size = type.getSerializedSizeProvider(const_cast<void*>(sample))();
    eprosima::fastrtps::rtps::SerializedPayload_t payload(max_size);
    if (!type.serialize(const_cast<void*>(sample), &payload))
      throw std::runtime_error("CDR serialization of " + std::string(type_name_) + " failed");
    bytes.assign(payload.data, payload.data + payload.length);
  }
  void deserialize(const std::uint8_t* bytes, std::size_t size, void* sample) const override {
    PubSubT type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
    std::copy_n(bytes, size, payload.data);
    payload.length = static_cast<std::uint32_t>(size);
    if (!type.deserialize(&payload, sample))
      throw std::runtime_error("CDR bytes do not decode as " + std::string(type_name_));
  }

 private:
  std::string_view type_name_;
  std::string_view idl_file_;
};

}  // namespace

const SignalCodec& codec_for(std::size_t signal_index) {
  static const TypedCodec<BogieTruth, bogie::PlantState, bogie::PlantStatePubSubType> truth(
      "maglev::bogie::PlantState", "maglev_bogie.idl");
  static const TypedCodec<GapReadings, bogie::GapMeasurement, bogie::GapMeasurementPubSubType> gaps(
      "maglev::bogie::GapMeasurement", "maglev_bogie.idl");
  static const TypedCodec<CoilVoltages, bogie::CoilCommand, bogie::CoilCommandPubSubType> command(
      "maglev::bogie::CoilCommand", "maglev_bogie.idl");
  static const TypedCodec<CoilCurrents, bogie::CoilCurrent, bogie::CoilCurrentPubSubType> current(
      "maglev::bogie::CoilCurrent", "maglev_bogie.idl");
  static const TypedCodec<MagnetTruth, maggy::MagnetState, maggy::MagnetStatePubSubType> magnet(
      "maglev::maggy::MagnetState", "maglev_maggy.idl");
  static const TypedCodec<FieldReadings, maggy::FieldMeasurement, maggy::FieldMeasurementPubSubType>
      field("maglev::maggy::FieldMeasurement", "maglev_maggy.idl");
  static const TypedCodec<PwmDuties, maggy::PwmCommand, maggy::PwmCommandPubSubType> pwm(
      "maglev::maggy::PwmCommand", "maglev_maggy.idl");
  static const TypedCodec<SolenoidCurrents, maggy::SolenoidCurrent,
                          maggy::SolenoidCurrentPubSubType>
      solenoid("maglev::maggy::SolenoidCurrent", "maglev_maggy.idl");
  static const SignalCodec* const table[] = {&truth,  &gaps,  &command, &current,
                                             &magnet, &field, &pwm,     &solenoid};
  static_assert(std::size(table) == std::variant_size_v<Signal>);
  if (signal_index >= std::size(table))
    throw std::out_of_range("no codec for signal index " + std::to_string(signal_index));
  return *table[signal_index];
}

}  // namespace maglev::runtime
