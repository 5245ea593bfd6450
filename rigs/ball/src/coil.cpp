#include "maglev/ball/coil.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace maglev::ball {
namespace {

void validate(const CoilParameters& p) {
  if (!(p.resistance_ohm > 0.0) || !std::isfinite(p.resistance_ohm))
    throw std::invalid_argument("ball coil: resistance_ohm: expected a finite value > 0");
  if (!(p.supply_v >= 0.0) || !std::isfinite(p.supply_v))
    throw std::invalid_argument("ball coil: supply_v: expected a finite value >= 0");
  if (!(p.current_limit_a >= 0.0) || std::isnan(p.current_limit_a))
    throw std::invalid_argument("ball coil: current_limit_a: expected a value >= 0");
}

// Free R-L response from i0 towards i_inf over [0, t], τ = L/R: the end current and the
// integral of i.
struct Segment {
  double end_a;
  double integral_as;
};
Segment free_response(double i0_a, double i_inf_a, double tau_s, double t_s) {
  if (t_s <= 0.0) return {i0_a, 0.0};
  const double ratio = t_s / tau_s;
  const double one_minus_decay = -std::expm1(-ratio);  // 1 − e^{−t/τ}, no cancellation
  // i0·e^{−t/τ} + i_inf·(1 − e^{−t/τ}): no cancellation of i_inf when i0 ≈ 0.
  const double end_a = i0_a * (1.0 - one_minus_decay) + i_inf_a * one_minus_decay;
  const double integral_as = i_inf_a * t_s + (i0_a - i_inf_a) * tau_s * one_minus_decay;
  return {end_a, integral_as};
}

}  // namespace

RlCoil::RlCoil(CoilParameters params, double initial_current_a)
    : params_(params), current_a_(initial_current_a) {
  validate(params_);
  if (!std::isfinite(initial_current_a) || std::abs(initial_current_a) > params_.current_limit_a)
    throw std::invalid_argument("ball coil: initial current " + std::to_string(initial_current_a) +
                                " A: expected a finite value within the current limit");
}

CoilStep RlCoil::step(double commanded_voltage_v, double inductance_h, double h_s) {
  if (!(h_s >= 0.0) || !std::isfinite(h_s))
    throw std::invalid_argument("ball coil: step length must be finite and >= 0");
  if (!(inductance_h > 0.0) || !std::isfinite(inductance_h))
    throw std::invalid_argument("ball coil: inductance " + std::to_string(inductance_h) +
                                " H: expected a finite value > 0");

  CoilStep result;
  // An open circuit carries no current.
  if (condition_.open) {
    current_a_ = 0.0;
    result.status = coil_status::kOpenCircuit;
    return result;
  }
  const double supply_v = params_.supply_v * condition_.supply_scale;
  double voltage_v = 0.0;
  if (std::isnan(commanded_voltage_v)) {
    result.status |= coil_status::kSupplySaturated;
  } else {
    voltage_v = std::clamp(commanded_voltage_v, -supply_v, supply_v);
    if (voltage_v != commanded_voltage_v) result.status |= coil_status::kSupplySaturated;
  }
  // Shorted terminals: 0 V across the coil, the current decays with τ.
  if (condition_.shorted) {
    voltage_v = 0.0;
    result.status |= coil_status::kShorted;
  }
  const double limit_a = std::min(params_.current_limit_a, condition_.current_limit_a);
  // A limit lowered below the present current: the driver holds it at the new limit at once.
  current_a_ = std::clamp(current_a_, -limit_a, limit_a);
  if (h_s == 0.0) {
    result.mean_current_a = result.end_current_a = current_a_;
    result.mean_voltage_v = voltage_v;
    return result;
  }

  const double r = params_.resistance_ohm;
  const double tau_s = inductance_h / r;
  const double i_inf_a = voltage_v / r;
  // The response is monotone towards i_inf: it reaches ±limit only if i_inf lies beyond it.
  double t_free_s = h_s;
  double held_a = 0.0;
  if (std::abs(i_inf_a) > limit_a) {
    held_a = std::copysign(limit_a, i_inf_a);
    // i(t*) = held: t* = τ·ln((i_inf − i0) / (i_inf − held)); 0 when already at the limit.
    const double t_star_s =
        tau_s * std::log(std::max((i_inf_a - current_a_) / (i_inf_a - held_a), 1.0));
    if (t_star_s < h_s) {
      t_free_s = t_star_s;
      result.status |= coil_status::kCurrentLimited;
    }
  }
  const Segment free = free_response(current_a_, i_inf_a, tau_s, t_free_s);
  const double t_held_s = h_s - t_free_s;
  const double held_voltage_v = r * held_a;  // what holds the current at the limit
  result.end_current_a = t_held_s > 0.0 ? held_a : free.end_a;
  result.mean_current_a = (free.integral_as + held_a * t_held_s) / h_s;
  result.mean_voltage_v = (voltage_v * t_free_s + held_voltage_v * t_held_s) / h_s;
  result.energy_j = voltage_v * free.integral_as + held_voltage_v * held_a * t_held_s;
  current_a_ = result.end_current_a;
  return result;
}

CoilState coil_state(const CoilStep& step, double h_s) {
  if (!(h_s > 0.0) || !std::isfinite(h_s))
    throw std::invalid_argument("ball coil: step length must be finite and > 0");
  return CoilState{step.mean_current_a, step.mean_voltage_v, step.energy_j / h_s, step.status};
}

}  // namespace maglev::ball
