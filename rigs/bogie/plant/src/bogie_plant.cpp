#include "maglev/plant/bogie_plant.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "maglev/bogie/signals.hpp"
#include "maglev/bogie/topics.hpp"
#include "maglev/core/rk4.hpp"

namespace maglev::plant {
namespace {

constexpr double kSecondsPerNs = 1e-9;

BogiePlantConfig validated(BogiePlantConfig config) {
  if (config.substeps < 1)
    throw std::invalid_argument("bogie plant: substeps must be >= 1, got " +
                                std::to_string(config.substeps));
  if (!std::isfinite(config.coils.force_per_amp_n_per_a))
    throw std::invalid_argument("bogie plant: coils.force_per_amp_n_per_a must be finite");
  const BogieInitialOffset& o = config.initial;
  for (const double v :
       {o.z_m, o.alpha_rad, o.beta_rad, o.z_rate_m_s, o.alpha_rate_rad_s, o.beta_rate_rad_s})
    if (!std::isfinite(v))
      throw std::invalid_argument("bogie plant: initial offsets must be finite");
  return config;
}

BogieState initial_state(const BogieModel& model, const BogieInitialOffset& offset) {
  BogieState state;
  state.z() = model.equilibrium_gap_m() + offset.z_m;
  state.alpha() = offset.alpha_rad;
  state.beta() = offset.beta_rad;
  state.z_rate() = offset.z_rate_m_s;
  state.alpha_rate() = offset.alpha_rate_rad_s;
  state.beta_rate() = offset.beta_rate_rad_s;
  const PoleArray gaps = pole_gaps(model.params(), state.z(), state.alpha(), state.beta());
  for (std::size_t i = 0; i < kPoles; ++i)
    if (!(gaps[i] > 0.0))
      throw std::invalid_argument("bogie plant: the initial offsets put pole " +
                                  std::to_string(i + 1) + " at a non-positive gap (" +
                                  std::to_string(gaps[i] * 1e3) + " mm)");
  return state;
}

}  // namespace

BogiePlant::Ports BogiePlant::declare_ports(PortList& ports, bool coils_enabled) {
  Ports declared{ports.output<BogieTruth>(topics::kBogieTruth)};
  // The plant's output is y_k = g(x_k): the currents only act over the step that follows.
  if (coils_enabled)
    declared.currents_in = ports.input<CoilCurrents>(topics::kBogieCoilCurrent, Feedthrough::kNone);
  return declared;
}

BogiePlant::BogiePlant(BogiePlantConfig config)
    : config_(validated(std::move(config))),
      model_(config_.params, config_.convention, config_.force_law, config_.paper_reference_gap_m),
      schedule_(bogie_disturbance_schedule(config_.disturbances)),
      state_(initial_state(model_, config_.initial)),
      port_(declare_ports(mutable_ports(), config_.coils.enabled)) {}

void BogiePlant::output(const StepContext& ctx, const InputFrame& /*in*/, OutputFrame& out) {
  BogieTruth truth;
  truth.z_m = state_.z();
  truth.alpha_rad = state_.alpha();
  truth.beta_rad = state_.beta();
  truth.z_rate_m_s = state_.z_rate();
  truth.alpha_rate_rad_s = state_.alpha_rate();
  truth.beta_rate_rad_s = state_.beta_rate();
  truth.pole_gap_m = pole_gaps(model_.params(), state_.z(), state_.alpha(), state_.beta());
  truth.pole_force_n = model_.pole_forces(truth.pole_gap_m);
  truth.coil_force_n = applied_coil_force_n_;
  truth.disturbance = bogie_disturbance_at(schedule_, ctx.time_ns);
  out.set(port_.truth_out, truth);
}

void BogiePlant::advance(const StepContext& ctx, const InputFrame& in) {
  if (ctx.period_ns <= 0)
    throw std::invalid_argument("bogie plant: period_ns must be positive, got " +
                                std::to_string(ctx.period_ns));

  // Coil force k_f · i per pole, the step's mean current held over the whole period.
  PoleArray coil_force_n{};
  if (config_.coils.enabled) {
    const CoilCurrents& currents = in.get(port_.currents_in);
    for (std::size_t i = 0; i < kPoles; ++i) {
      if (!std::isfinite(currents.current_a[i])) {
        std::ostringstream message;
        message << "bogie plant: non-finite coil current on pole " << i + 1
                << " at t = " << ctx.time_s() << " s";
        throw ModelError(message.str());
      }
      coil_force_n[i] = config_.coils.force_per_amp_n_per_a * currents.current_a[i];
    }
  }

  // Substep boundaries in integer ns so that disturbance edges on them are exact. The
  // disturbance is sampled at the start of each substep and held over it (zero-order hold):
  // an edge inside a substep acts from the next boundary, never half-way through an RK4 stage.
  const std::int64_t substeps = config_.substeps;
  for (std::int64_t j = 0; j < substeps; ++j) {
    const std::int64_t begin_ns = ctx.time_ns + ctx.period_ns * j / substeps;
    const std::int64_t end_ns = ctx.time_ns + ctx.period_ns * (j + 1) / substeps;
    const BogieDisturbance disturbance = bogie_disturbance_at(schedule_, begin_ns);
    const auto derivative = [&](double /*t_s*/, const BogieState::Vector& x) {
      return model_.derivatives(x, disturbance, coil_force_n);
    };
    state_.x = rk4_step(derivative, static_cast<double>(begin_ns) * kSecondsPerNs, state_.x,
                        static_cast<double>(end_ns - begin_ns) * kSecondsPerNs);
  }
  applied_coil_force_n_ = coil_force_n;

  const double t_end_s = static_cast<double>(ctx.time_ns + ctx.period_ns) * kSecondsPerNs;
  if (!state_.x.allFinite()) {
    std::ostringstream message;
    message << "bogie plant: state became non-finite at t = " << t_end_s
            << " s (z, alpha, beta, rates = " << state_.x.transpose() << ")";
    throw ModelError(message.str());
  }
  const PoleArray gaps = pole_gaps(model_.params(), state_.z(), state_.alpha(), state_.beta());
  for (std::size_t i = 0; i < kPoles; ++i) {
    if (gaps[i] <= 0.0) {
      std::ostringstream message;
      message << "bogie plant: pole " << i + 1 << " touched the rail at t = " << t_end_s
              << " s (gap " << gaps[i] * 1e3 << " mm)";
      throw ModelError(message.str());
    }
  }
}

}  // namespace maglev::plant
