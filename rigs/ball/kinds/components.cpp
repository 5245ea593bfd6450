#include "components.hpp"

namespace maglev::ball {

BallPlantComponent::Ports BallPlantComponent::declare_ports(PortList& ports) {
  return {ports.input<CoilState>(kCurrentTopic, Feedthrough::kNone),
          ports.output<BallTruth>(kTruthTopic)};
}

BallPlantComponent::BallPlantComponent(BallDynamics dynamics)
    : dynamics_(std::move(dynamics)), port_(declare_ports(mutable_ports())) {}

void BallPlantComponent::output(const StepContext&, const InputFrame&, OutputFrame& out) {
  out.set(port_.truth, dynamics_.truth());
}

void BallPlantComponent::advance(const StepContext& ctx, const InputFrame& in) {
  dynamics_.step(in.get(port_.current).current_a, ctx.period_s());
}

BallSensorComponent::Ports BallSensorComponent::declare_ports(PortList& ports) {
  return {ports.input<BallTruth>(kTruthTopic), ports.output<BallGapReading>(kGapTopic)};
}

BallSensorComponent::BallSensorComponent(OpticalGapSensor sensor)
    : sensor_(std::move(sensor)), port_(declare_ports(mutable_ports())) {}

void BallSensorComponent::output(const StepContext&, const InputFrame& in, OutputFrame& out) {
  out.set(port_.gap, sensor_.sample(in.get(port_.truth).gap_m));
}

BallAmplifierComponent::Ports BallAmplifierComponent::declare_ports(PortList& ports) {
  return {ports.input<CoilVoltageCommand>(kCommandTopic), ports.output<CoilState>(kCurrentTopic)};
}

BallAmplifierComponent::BallAmplifierComponent(RlCoil coil, double inductance_h)
    : coil_(std::move(coil)), inductance_h_(inductance_h), port_(declare_ports(mutable_ports())) {}

void BallAmplifierComponent::output(const StepContext& ctx, const InputFrame& in,
                                    OutputFrame& out) {
  const CoilStep step = coil_.step(in.get(port_.command).voltage_v, inductance_h_, ctx.period_s());
  out.set(port_.current, coil_state(step, ctx.period_s()));
}

BallControllerComponent::Ports BallControllerComponent::declare_ports(PortList& ports) {
  return {ports.input<BallGapReading>(kGapTopic),
          ports.input<CoilState>(kCurrentTopic, Feedthrough::kNone),
          ports.output<CoilVoltageCommand>(kCommandTopic)};
}

BallControllerComponent::BallControllerComponent(BallController controller)
    : controller_(std::move(controller)), port_(declare_ports(mutable_ports())) {}

void BallControllerComponent::output(const StepContext& ctx, const InputFrame& in,
                                     OutputFrame& out) {
  out.set(port_.command, controller_.command(ctx.time_s(), ctx.period_s(), in.get(port_.gap)));
}

void BallControllerComponent::advance(const StepContext&, const InputFrame& in) {
  controller_.observe_coil(in.get(port_.current));
}

}  // namespace maglev::ball
