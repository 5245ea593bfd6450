#pragma once
// The ball rig's models as components (core/component.hpp): ports and stepping only, the
// physics is in rigs/ball/include/maglev/ball/.
//
//   plant ──ball/truth──► sensor ──ball/gap──► controller ──ball/coil_command──► amplifier
//     ▲                                           ▲                                  │
//     └──────────────────── ball/coil_current ────┴──────────────────────────────────┘

#include <optional>

#include "maglev/ball/ball_dynamics.hpp"
#include "maglev/ball/coil.hpp"
#include "maglev/ball/controller.hpp"
#include "maglev/ball/optical_sensor.hpp"
#include "maglev/ball/signals.hpp"
#include "maglev/core/coil_condition.hpp"
#include "maglev/core/component.hpp"

namespace maglev::ball {

inline constexpr const char* kTruthTopic = "ball/truth";
inline constexpr const char* kGapTopic = "ball/gap";
inline constexpr const char* kCommandTopic = "ball/coil_command";
inline constexpr const char* kCurrentTopic = "ball/coil_current";

// y_k = the ball's state (it does not depend on i_k); integrates [t_k, t_k+1) holding i_k.
class BallPlantComponent final : public Component {
 public:
  struct Ports {
    InputPort<CoilState> current;
    OutputPort<BallTruth> truth;
  };
  static Ports declare_ports(PortList& ports);
  explicit BallPlantComponent(BallDynamics dynamics);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  void advance(const StepContext& ctx, const InputFrame& in) override;

 private:
  BallDynamics dynamics_;
  Ports port_;
};

class BallSensorComponent final : public Component {
 public:
  struct Ports {
    InputPort<BallTruth> truth;
    OutputPort<BallGapReading> gap;
  };
  static Ports declare_ports(PortList& ports);
  explicit BallSensorComponent(OpticalGapSensor sensor);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;

 private:
  OpticalGapSensor sensor_;
  Ports port_;
};

// The coil behind its amplifier: the mean current over [t_k, t_k+1) under the command u_k.
class BallAmplifierComponent final : public Component, public CoilFaultTarget {
 public:
  struct Ports {
    InputPort<CoilVoltageCommand> command;
    OutputPort<CoilState> current;
  };
  static Ports declare_ports(PortList& ports);
  BallAmplifierComponent(RlCoil coil, double inductance_h);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  std::size_t coil_count() const override { return 1; }
  void set_coil_condition(std::size_t, const CoilCondition& condition) override {
    coil_.set_condition(condition);
  }

 private:
  RlCoil coil_;
  double inductance_h_;
  Ports port_;
};

// u_k from the gap reading m_k; the coil's current i_k enters from the next command on (no
// direct feedthrough, which would close a loop within the step).
class BallControllerComponent final : public Component {
 public:
  struct Ports {
    InputPort<BallGapReading> gap;
    InputPort<CoilState> current;
    OutputPort<CoilVoltageCommand> command;
  };
  static Ports declare_ports(PortList& ports);
  explicit BallControllerComponent(BallController controller);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  void advance(const StepContext& ctx, const InputFrame& in) override;

 private:
  BallController controller_;
  Ports port_;
};

}  // namespace maglev::ball
