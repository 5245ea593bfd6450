#include "maglev/field_sensors/field_sensor.hpp"

#include <cmath>
#include <stdexcept>

#include "maglev/core/component.hpp"
#include "maglev/maggy/signals.hpp"

namespace maglev::field_sensors {

double quantisation_step_t(const FieldSensorParameters& p) {
  if (p.lsb_t > 0.0) return p.lsb_t;
  if (p.quantization_bits == 0) return 0.0;
  return 2.0 * p.range_t / std::ldexp(1.0, p.quantization_bits);
}

void validate(const FieldSensorParameters& p) {
  if (!(p.range_t > 0.0) || !std::isfinite(p.range_t))
    throw std::invalid_argument("field sensor: range_t must be finite and > 0");
  // 2^bits must be exact in a double and the codes must fit the mantissa.
  if (p.quantization_bits < 0 || p.quantization_bits > 52)
    throw std::invalid_argument("field sensor: quantization_bits must be in [0, 52]");
  if (!(p.lsb_t >= 0.0) || !std::isfinite(p.lsb_t) || p.lsb_t > p.range_t)
    throw std::invalid_argument("field sensor: lsb_t must be finite, >= 0 and <= range_t");
  if (!(p.noise_std_t >= 0.0) || !std::isfinite(p.noise_std_t))
    throw std::invalid_argument("field sensor: noise_std_t must be finite and >= 0");
  if (!(p.gain > 0.0) || !std::isfinite(p.gain))
    throw std::invalid_argument("field sensor: gain must be finite and > 0");
  for (const double b : p.bias_t)
    if (!std::isfinite(b)) throw std::invalid_argument("field sensor: bias_t must be finite");
  if (!(p.drift_std_t_per_sqrt_s >= 0.0) || !std::isfinite(p.drift_std_t_per_sqrt_s))
    throw std::invalid_argument("field sensor: drift_std_t_per_sqrt_s must be finite and >= 0");
  if (!(p.dropout_probability >= 0.0 && p.dropout_probability <= 1.0))
    throw std::invalid_argument("field sensor: dropout_probability must be in [0, 1]");
}

FieldSensor::FieldSensor(FieldSensorParameters params, std::uint64_t seed)
    : params_(params), random_(seed) {
  validate(params_);
  lsb_t_ = quantisation_step_t(params_);
}

// Reading model per axis a, stage by stage (as the gap sensor):
//   drift_a,k = drift_a,k−1 + σ_d·√T·n1_a                 (random walk, Var = σ_d²·t)
//   y_a       = B_a + bias_a + drift_a,k + σ_n·n2_a       (white noise)
//   y_a       = clamp(y_a, −range, +range)                (kSaturated when any axis clips)
//   y_a       = q·clamp(round(y_a/q), −2^{bits−1}, 2^{bits−1} − 1)
//               (signed codes, q the LSB; +range itself would be code 2^{bits−1}, one past the
//               top: a two's-complement converter's top code is 2^{bits−1} − 1)
//   out_k     = y_{k−L}                                   (latency, L samples)
//   out_k     = out_{k−1} with kDropout, with probability p (dropout; the whole sensor)
// Draws per call, always in this order and always all seven: normals n1_x, n1_y, n1_z
// (drift), normals n2_x, n2_y, n2_z (noise), uniform u (dropout). The stream therefore
// depends only on the seed and the call count, never on parameter values or outcomes.
// Latency start-up: until L samples have been taken, the first sample is delivered.
// Dropout: the held sample keeps its own flags and gains kDropout; with nothing delivered
// yet, the fresh sample is delivered flagged kDropout.
FieldSample FieldSensor::sample(const Vec3& true_field_t, double period_s) {
  for (const double b : true_field_t)
    if (!std::isfinite(b)) throw ModelError("field sensor: true field is not finite");
  if (!(period_s >= 0.0) || !std::isfinite(period_s))
    throw std::invalid_argument("field sensor: period_s must be finite and >= 0");

  Vec3 drift_draw{};
  Vec3 noise_draw{};
  for (double& d : drift_draw) d = random_.normal();
  for (double& d : noise_draw) d = random_.normal();
  const double dropout_draw = random_.uniform();

  const double drift_scale = params_.drift_std_t_per_sqrt_s * std::sqrt(period_s);
  FieldSample fresh;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    drift_t_[axis] += drift_scale * drift_draw[axis];
    double y = params_.gain * true_field_t[axis] + params_.bias_t[axis] + drift_t_[axis] +
               params_.noise_std_t * noise_draw[axis];
    if (std::abs(y) > params_.range_t) {
      y = std::copysign(params_.range_t, y);
      fresh.status |= field_status::kSaturated;
    }
    if (lsb_t_ > 0.0) {
      const double half_codes = params_.quantization_bits > 0
                                    ? std::ldexp(1.0, params_.quantization_bits - 1)
                                    : std::floor(params_.range_t / lsb_t_) + 1.0;
      const double code =
          std::fmin(std::fmax(std::round(y / lsb_t_), -half_codes), half_codes - 1.0);
      y = code * lsb_t_;
    }
    fresh.field_t[axis] = y;
  }

  pipeline_.push_back(fresh);
  if (pipeline_.size() > static_cast<std::size_t>(params_.latency_samples) + 1)
    pipeline_.pop_front();
  FieldSample delivered = pipeline_.front();

  if (dropout_draw < params_.dropout_probability) {
    if (has_delivered_) delivered = last_delivered_;
    delivered.status |= field_status::kDropout;
  }

  last_delivered_ = delivered;
  has_delivered_ = true;
  return delivered;
}

}  // namespace maglev::field_sensors
