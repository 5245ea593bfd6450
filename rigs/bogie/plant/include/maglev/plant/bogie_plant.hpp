#pragma once
// The bogie plant as a component: publishes its true state (no feedthrough) and integrates
// seed 000's dynamics over each period with fixed-step RK4, holding the coil currents.

#include <vector>

#include "maglev/bogie/signals.hpp"
#include "maglev/core/component.hpp"
#include "maglev/plant/bogie_disturbances.hpp"
#include "maglev/plant/bogie_model.hpp"
#include "maglev/plant/bogie_parameters.hpp"

namespace maglev::plant {

// Initial state as offsets from the equilibrium (physical: the force-balance gap; paper_eq20:
// its reference gap).
struct BogieInitialOffset {
  double z_m = 0.0;
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
  double z_rate_m_s = 0.0;
  double alpha_rate_rad_s = 0.0;
  double beta_rate_rad_s = 0.0;
};

struct BogiePlantConfig {
  BogieParameters params;
  BogieConvention convention = BogieConvention::kPhysical;
  ForceLaw force_law = ForceLaw::kNonlinear;
  DampingCoilParameters coils;
  int substeps = 1;                      // RK4 steps per plant period
  double paper_reference_gap_m = 0.027;  // paper_eq20: the gap its figures start from (27 mm)
  BogieInitialOffset initial;
  std::vector<DisturbanceEvent> disturbances;
};

class BogiePlant final : public Component {
 public:
  struct Ports {
    OutputPort<BogieTruth> truth_out;
    InputPort<CoilCurrents> currents_in{0};  // declared only when the coils are enabled
  };
  static Ports declare_ports(PortList& ports, bool coils_enabled);
  explicit BogiePlant(BogiePlantConfig config);

  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  void advance(const StepContext& ctx, const InputFrame& in) override;

  const BogieModel& model() const { return model_; }
  const BogieState& state() const { return state_; }

 private:
  BogiePlantConfig config_;
  BogieModel model_;
  BogieDisturbanceSchedule schedule_;
  BogieState state_;
  Ports port_;
  // Coil forces held over the last advance (output() cannot read the current input, so it
  // reports these); zero before the first advance.
  PoleArray applied_coil_force_n_{};
};

}  // namespace maglev::plant
