// The ball rig's participant kinds: scenario message -> model -> component, and each kind's
// own field checks (reported at the field's line; the models' own checks stay as a second
// line, reported at the participant's).
#include "components.hpp"
#include "maglev/core/rng.hpp"
#include "maglev/registry/kind.hpp"
#include "maglev_ball.pb.h"
#include "scenario.pb.h"

namespace maglev::ball {
namespace {

namespace sc = maglev::scenario;
using registry::ConfigCheck;
using registry::join_path;
using registry::KindContext;

BallParameters to_parameters(const sc::BallParameters& p) {
  BallParameters params;
  params.mass_kg = p.mass_kg();
  params.radius_m = p.radius_m();
  params.gravity_m_s2 = p.gravity_m_s2();
  params.force_constant_n_m2_a2 = p.force_constant_n_m2_a2();
  params.force_offset_m = p.force_offset_m();
  params.coil_inductance_h = p.coil_inductance_h();
  params.travel_gap_m = p.travel_gap_m();
  params.stand_at_travel_end = p.stand_at_travel_end();
  return params;
}

CoilParameters to_coil(const sc::BallCoil& c) {
  CoilParameters coil;
  coil.resistance_ohm = c.resistance_ohm();
  coil.supply_v = c.supply_v();
  coil.current_limit_a = c.current_limit_a();
  return coil;
}

GapSetpointSchedule to_schedule(const sc::BallController& c) {
  if (c.has_profile()) {
    std::vector<SetpointKnot> knots;
    for (const auto& knot : c.profile().knot()) knots.push_back({knot.time_s(), knot.gap_m()});
    return GapSetpointSchedule(std::move(knots));
  }
  if (c.has_steps()) {
    std::vector<SetpointKnot> steps;
    for (const auto& step : c.steps().step()) steps.push_back({step.time_s(), step.gap_m()});
    return GapSetpointSchedule::steps(c.steps().initial_gap_m(), steps);
  }
  const sc::BallLiftOff& lift = c.lift_off();  // the default set-point: lift off the post
  return GapSetpointSchedule::lift_off(lift.from_gap_m(), lift.to_gap_m(), lift.start_s(),
                                       lift.ramp_s());
}

void check_parameters(const sc::BallParameters& p, const std::string& key, ConfigCheck& check) {
  check.positive(key, "mass_kg", p.mass_kg());
  check.positive(key, "radius_m", p.radius_m());
  check.positive(key, "gravity_m_s2", p.gravity_m_s2());
  check.positive(key, "force_constant_n_m2_a2", p.force_constant_n_m2_a2());
  check.non_negative(key, "force_offset_m", p.force_offset_m());
  check.positive(key, "coil_inductance_h", p.coil_inductance_h());
  check.positive(key, "travel_gap_m", p.travel_gap_m());
}

void check_coil(const sc::BallCoil& c, const std::string& key, ConfigCheck& check) {
  check.positive(key, "resistance_ohm", c.resistance_ohm());
  check.positive(key, "inductance_h", c.inductance_h());
  check.positive(key, "supply_v", c.supply_v());
  check.positive(key, "current_limit_a", c.current_limit_a());
}

void check_plant(const sc::BallPlant& plant, const KindContext& context, ConfigCheck& check) {
  check_parameters(plant.parameters(), join_path(context.key, "parameters"), check);
  check.int_in_range(context.key, "substeps", plant.substeps(), 1, 1'000'000);
  if (plant.has_initial_gap_m() &&
      check.positive(context.key, "initial_gap_m", plant.initial_gap_m()) &&
      plant.initial_gap_m() > plant.parameters().travel_gap_m())
    check.error(join_path(context.key, "initial_gap_m"),
                "expected a gap within the travel (<= parameters.travel_gap_m " +
                    registry::format_number(plant.parameters().travel_gap_m()) + " m), got " +
                    registry::format_number(plant.initial_gap_m()));
  check.finite(context.key, "initial_velocity_m_s", plant.initial_velocity_m_s());
}

void check_sensor(const sc::BallSensor& sensor, const KindContext& context, ConfigCheck& check) {
  const std::string& key = context.key;
  check.positive(key, "gain", sensor.gain());
  check.finite(key, "offset_m", sensor.offset_m());
  check.non_negative(key, "noise_std_m", sensor.noise_std_m());
  check.non_negative(key, "resolution_m", sensor.resolution_m());
  check.in_range(key, "dropout_probability", sensor.dropout_probability(), 0.0, 1.0);
  if (check.finite(key, "range_min_m", sensor.range_min_m()) &&
      check.finite(key, "range_max_m", sensor.range_max_m()) &&
      !(sensor.range_max_m() > sensor.range_min_m()))
    check.error(join_path(key, "range_max_m"), "expected range_max_m > range_min_m");
}

void check_amplifier(const sc::BallAmplifier& amplifier, const KindContext& context,
                     ConfigCheck& check) {
  check_coil(amplifier.coil(), join_path(context.key, "coil"), check);
}

void check_controller(const sc::BallController& c, const KindContext& context, ConfigCheck& check) {
  const std::string& key = context.key;
  check_parameters(c.model(), join_path(key, "model"), check);
  check_coil(c.coil(), join_path(key, "coil"), check);
  check.positive(key, "position_bandwidth_rad_s", c.position_bandwidth_rad_s());
  check.positive(key, "position_damping", c.position_damping());
  check.non_negative(key, "integral_rate_rad_s", c.integral_rate_rad_s());
  check.non_negative(key, "integral_limit_m_s2", c.integral_limit_m_s2());
  check.non_negative(key, "velocity_filter_s", c.velocity_filter_s());
  check.positive(key, "current_bandwidth_rad_s", c.current_bandwidth_rad_s());
  check.non_negative(key, "current_integral_rate_rad_s", c.current_integral_rate_rad_s());
  if (c.has_steps() || c.has_profile()) {
    const bool steps = c.has_steps();
    const std::string steps_key = join_path(key, steps ? "steps" : "profile");
    if (steps) check.positive(steps_key, "initial_gap_m", c.steps().initial_gap_m());
    if (!steps && c.profile().knot_size() == 0)
      check.error(join_path(steps_key, "knot"), "expected at least one knot");
    const auto& knots = steps ? c.steps().step() : c.profile().knot();
    const char* name = steps ? "step" : "knot";
    double previous_s = 0.0;
    for (int i = 0; i < knots.size(); ++i) {
      const auto& step = knots[i];
      const std::string step_key =
          join_path(steps_key, std::string(name) + "[" + std::to_string(i) + "]");
      if (check.required(step.has_time_s(), step_key, "time_s") &&
          check.time(step_key, "time_s", step.time_s())) {
        if (step.time_s() < previous_s)
          check.error(join_path(step_key, "time_s"),
                      "expected time order (after " + registry::format_number(previous_s) +
                          " s), got " + registry::format_number(step.time_s()));
        previous_s = step.time_s();
      }
      if (check.required(step.has_gap_m(), step_key, "gap_m"))
        check.positive(step_key, "gap_m", step.gap_m());
    }
  } else {
    const std::string lift_key = join_path(key, "lift_off");
    check.positive(lift_key, "from_gap_m", c.lift_off().from_gap_m());
    check.positive(lift_key, "to_gap_m", c.lift_off().to_gap_m());
    check.time(lift_key, "start_s", c.lift_off().start_s());
    check.positive(lift_key, "ramp_s", c.lift_off().ramp_s());
  }
}

}  // namespace

void register_kinds(registry::Registry& registry) {
  using registry::make_kind;
  registry.add_kind(make_kind<sc::BallPlant>(
      "ball_plant", "maglev-plant", registry::fixed_ports(&BallPlantComponent::declare_ports),
      [](const sc::BallPlant& plant, const KindContext&) {
        const BallParameters params = to_parameters(plant.parameters());
        return std::make_unique<BallPlantComponent>(
            plant.has_initial_gap_m() ? BallDynamics(params, plant.initial_gap_m(),
                                                     plant.initial_velocity_m_s(), plant.substeps())
                                      : BallDynamics(params, plant.substeps()));
      },
      check_plant));
  registry.add_kind(make_kind<sc::BallSensor>(
      "ball_sensor", "maglev-sensors", registry::fixed_ports(&BallSensorComponent::declare_ports),
      [](const sc::BallSensor& s, const KindContext& context) {
        OpticalSensorParameters params;
        params.gain = s.gain();
        params.offset_m = s.offset_m();
        params.noise_std_m = s.noise_std_m();
        params.range_min_m = s.range_min_m();
        params.range_max_m = s.range_max_m();
        params.resolution_m = s.resolution_m();
        params.dropout_probability = s.dropout_probability();
        // The noise stream of this participant: a function of the scenario's seed and its name.
        const std::uint64_t seed =
            derive_seed(context.scenario.seed(), context.participant.name(), 0);
        return std::make_unique<BallSensorComponent>(OpticalGapSensor(params, seed));
      },
      check_sensor));
  registry.add_kind(make_kind<sc::BallAmplifier>(
      "ball_amplifier", "maglev-amplifier",
      registry::fixed_ports(&BallAmplifierComponent::declare_ports),
      [](const sc::BallAmplifier& a, const KindContext&) {
        return std::make_unique<BallAmplifierComponent>(RlCoil(to_coil(a.coil())),
                                                        a.coil().inductance_h());
      },
      check_amplifier));
  registry.add_kind(make_kind<sc::BallController>(
      "ball_controller", "maglev-controller",
      registry::fixed_ports(&BallControllerComponent::declare_ports),
      [](const sc::BallController& c, const KindContext&) {
        CoilParameters coil = to_coil(c.coil());
        BallParameters model = to_parameters(c.model());
        model.coil_inductance_h = c.coil().inductance_h();
        BallControllerParameters params = controller_parameters_for(model, coil);
        params.position_bandwidth_rad_s = c.position_bandwidth_rad_s();
        params.position_damping = c.position_damping();
        params.integral_rate_rad_s = c.integral_rate_rad_s();
        params.integral_limit_m_s2 = c.integral_limit_m_s2();
        params.velocity_filter_s = c.velocity_filter_s();
        params.current_bandwidth_rad_s = c.current_bandwidth_rad_s();
        params.current_integral_rate_rad_s = c.current_integral_rate_rad_s();
        return std::make_unique<BallControllerComponent>(BallController(params, to_schedule(c)));
      },
      check_controller));
}

}  // namespace maglev::ball
