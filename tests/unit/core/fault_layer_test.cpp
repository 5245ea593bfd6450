// The fault layer around a component: what each scheduled fault does to its outputs (and, for
// coil faults, to the model), at which steps, and that every random draw is reproducible.
#include "maglev/core/fault_layer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "maglev/bogie/signals.hpp"
#include "maglev/core/coil_condition.hpp"

namespace maglev {
namespace {

// Four gap channels that read 10·c + step·0.001 (m), status 0: every change is visible.
class Ramp final : public Component {
 public:
  Ramp() {
    gaps_ = declare_output<GapReadings>("test/gaps");
    echo_ = declare_output<CoilVoltages>("test/echo");
  }
  void output(const StepContext& ctx, const InputFrame&, OutputFrame& out) override {
    GapReadings reading;
    for (std::size_t c = 0; c < kPoles; ++c)
      reading.gap_m[c] = 10.0 * static_cast<double>(c) + static_cast<double>(ctx.step) * 0.001;
    out.set(gaps_, reading);
    CoilVoltages echo;
    echo.voltage_v[0] = static_cast<double>(ctx.step);
    out.set(echo_, echo);
  }

 private:
  OutputPort<GapReadings> gaps_{0};
  OutputPort<CoilVoltages> echo_{0};
};

// Records the coil conditions the layer sets.
class Coils final : public Component, public CoilFaultTarget {
 public:
  Coils() { out_ = declare_output<CoilVoltages>("test/coils"); }
  void output(const StepContext&, const InputFrame&, OutputFrame& out) override {
    out.set(out_, CoilVoltages{});
  }
  std::size_t coil_count() const override { return 2; }
  void set_coil_condition(std::size_t coil, const CoilCondition& condition) override {
    conditions.at(coil) = condition;
  }
  std::array<CoilCondition, 2> conditions{};

 private:
  OutputPort<CoilVoltages> out_{0};
};

const ReadingChannels kGapChannels = reading_channels<GapReadings>(
    kPoles, gap_status::kDropout, [](const GapReadings&) { return kPoles; },
    [](GapReadings& r, std::size_t c) {
      return std::pair<std::span<double>, std::uint32_t&>{std::span(&r.gap_m[c], 1), r.status[c]};
    });

FaultHooks hooks(std::vector<std::uint64_t>* kills = nullptr) {
  FaultHooks out;
  out.readings = [](SignalTypeId type) {
    return type == signal_type<GapReadings>() ? &kGapChannels : nullptr;
  };
  out.kill = [kills](const ScheduledFault& fault) {
    if (kills != nullptr) kills->push_back(fault.start_step);
  };
  return out;
}

ScheduledFault fault(FaultKind kind, std::uint64_t start, std::uint64_t end,
                     std::optional<std::size_t> channel = std::nullopt, double value = 0.0) {
  ScheduledFault f;
  f.kind = kind;
  f.participant = "sensors";
  f.start_step = start;
  f.end_step = end;
  f.topic = "test/gaps";
  f.channel = channel;
  f.value = value;
  f.seed = 42;
  return f;
}

struct Step {
  GapReadings gaps;
  CoilVoltages echo;
};

// Steps the component at 0..steps−1 and returns what it published.
std::vector<Step> run(Component& component, std::uint64_t steps) {
  std::vector<Step> published;
  std::vector<Signal> values(component.outputs().size());
  std::vector<std::uint8_t> written(values.size());
  for (std::uint64_t k = 0; k < steps; ++k) {
    OutputFrame out(values, written);
    const InputFrame in({});
    component.output({k, static_cast<std::int64_t>(k) * 1000, 1000}, in, out);
    published.push_back({values[0].get<GapReadings>(), values[1].get<CoilVoltages>()});
  }
  return published;
}

FaultLayer layer(std::vector<ScheduledFault> faults, std::vector<std::uint64_t>* kills = nullptr) {
  return FaultLayer(std::make_unique<Ramp>(), std::move(faults), hooks(kills));
}

TEST(FaultLayer, WithoutActiveFaultsEveryOutputIsTheComponents) {
  auto faulty = layer({fault(FaultKind::kSensorStuck, 100, 200, 1)});
  Ramp plain;
  const auto a = run(faulty, 10);
  const auto b = run(plain, 10);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].gaps.gap_m, b[k].gaps.gap_m);
    EXPECT_EQ(a[k].echo.voltage_v, b[k].echo.voltage_v);
  }
  EXPECT_EQ(faulty.outputs().size(), 2U);
  EXPECT_EQ(faulty.outputs()[0].topic, "test/gaps");
}

TEST(FaultLayer, AStuckSensorKeepsItsReadingFromTheStartUntilTheEndWithoutAFlag) {
  auto faulty = layer({fault(FaultKind::kSensorStuck, 3, 6, 2)});
  const auto out = run(faulty, 8);
  for (std::uint64_t k = 3; k < 6; ++k) {
    EXPECT_DOUBLE_EQ(out[k].gaps.gap_m[2], 20.003) << k;
    EXPECT_EQ(out[k].gaps.status[2], 0U) << "a stuck sensor does not say so";
    EXPECT_DOUBLE_EQ(out[k].gaps.gap_m[1], 10.0 + 0.001 * static_cast<double>(k));
  }
  EXPECT_DOUBLE_EQ(out[6].gaps.gap_m[2], 20.006) << "live again at the end step";
}

TEST(FaultLayer, ADropoutHoldsTheLastPublishedValueAndFlagsIt) {
  auto faulty = layer({fault(FaultKind::kSensorDropout, 4, 6)});  // every channel
  const auto out = run(faulty, 7);
  for (std::uint64_t k = 4; k < 6; ++k)
    for (std::size_t c = 0; c < kPoles; ++c) {
      EXPECT_DOUBLE_EQ(out[k].gaps.gap_m[c], out[3].gaps.gap_m[c]) << k << " " << c;
      EXPECT_EQ(out[k].gaps.status[c], gap_status::kDropout);
    }
  EXPECT_EQ(out[6].gaps.status[0], 0U);
  EXPECT_DOUBLE_EQ(out[6].gaps.gap_m[0], 0.006);
}

TEST(FaultLayer, ADropoutHoldsWhatWasSentWhateverTheOtherFaultsDo) {
  // Listed after the dropout, the bias must not be added again to the held value each step.
  auto faulty = layer({fault(FaultKind::kSensorDropout, 3, kToTheEnd, 0),
                       fault(FaultKind::kSensorBias, 1, kToTheEnd, 0, 0.5)});
  const auto out = run(faulty, 8);
  for (std::uint64_t k = 3; k < 8; ++k) EXPECT_DOUBLE_EQ(out[k].gaps.gap_m[0], 0.002 + 0.5) << k;
}

TEST(FaultLayer, ABiasAddsItsOffsetToItsChannelOnly) {
  auto faulty = layer({fault(FaultKind::kSensorBias, 2, kToTheEnd, 0, 0.5)});
  const auto out = run(faulty, 5);
  EXPECT_DOUBLE_EQ(out[1].gaps.gap_m[0], 0.001);
  EXPECT_DOUBLE_EQ(out[4].gaps.gap_m[0], 0.004 + 0.5);
  EXPECT_DOUBLE_EQ(out[4].gaps.gap_m[3], 30.004);
}

TEST(FaultLayer, NoiseIsTheSameForTheSameSeedAndOtherForAnother) {
  const auto noisy = [](std::uint64_t seed) {
    auto f = fault(FaultKind::kSensorNoise, 0, kToTheEnd, 1, 0.01);
    f.seed = seed;
    auto faulty = layer({f});
    return run(faulty, 200);
  };
  const auto a = noisy(7);
  const auto b = noisy(7);
  const auto c = noisy(8);
  double sum_sq = 0.0;
  bool differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].gaps.gap_m[1], b[k].gaps.gap_m[1]);
    differs = differs || a[k].gaps.gap_m[1] != c[k].gaps.gap_m[1];
    const double e = a[k].gaps.gap_m[1] - (10.0 + 0.001 * static_cast<double>(k));
    sum_sq += e * e;
    EXPECT_DOUBLE_EQ(a[k].gaps.gap_m[0], 0.001 * static_cast<double>(k));
  }
  EXPECT_TRUE(differs);
  const double rms = std::sqrt(sum_sq / static_cast<double>(a.size()));
  EXPECT_GT(rms, 0.008);
  EXPECT_LT(rms, 0.012);
}

TEST(FaultLayer, ADelayedTopicSendsTheSampleOfKPointsBefore) {
  auto f = fault(FaultKind::kTopicDelay, 5, 9);
  f.topic = "test/echo";
  f.samples = 3;
  auto faulty = layer({f});
  const auto out = run(faulty, 10);
  for (std::uint64_t k = 5; k < 9; ++k)
    EXPECT_DOUBLE_EQ(out[k].echo.voltage_v[0], static_cast<double>(k - 3)) << k;
  EXPECT_DOUBLE_EQ(out[9].echo.voltage_v[0], 9.0);
  EXPECT_DOUBLE_EQ(out[6].gaps.gap_m[0], 0.006) << "the other topic is on time";
}

TEST(FaultLayer, ADelayFromStepZeroHoldsTheFirstSample) {
  auto f = fault(FaultKind::kTopicDelay, 0, kToTheEnd);
  f.topic = "test/echo";
  f.samples = 2;
  auto faulty = layer({f});
  const auto out = run(faulty, 4);
  EXPECT_DOUBLE_EQ(out[0].echo.voltage_v[0], 0.0);
  EXPECT_DOUBLE_EQ(out[1].echo.voltage_v[0], 0.0);
  EXPECT_DOUBLE_EQ(out[3].echo.voltage_v[0], 1.0);
}

TEST(FaultLayer, ALostSampleIsTheLastOneAgainFlaggedAndTheDrawsAreSeeded) {
  const auto lossy = [](double p) {
    auto faulty = layer({fault(FaultKind::kTopicLoss, 1, kToTheEnd, std::nullopt, p)});
    return run(faulty, 400);
  };
  const auto all = lossy(1.0);
  for (std::size_t k = 1; k < all.size(); ++k) {
    EXPECT_DOUBLE_EQ(all[k].gaps.gap_m[3], 30.0) << "held from step 0";
    EXPECT_EQ(all[k].gaps.status[3], gap_status::kDropout);
  }
  const auto none = lossy(0.0);
  EXPECT_DOUBLE_EQ(none[399].gaps.gap_m[0], 0.399);
  const auto half = lossy(0.5);
  const auto again = lossy(0.5);
  std::size_t lost = 0;
  for (std::size_t k = 1; k < half.size(); ++k) {
    EXPECT_EQ(half[k].gaps.status[0], again[k].gaps.status[0]);
    lost += half[k].gaps.status[0] == gap_status::kDropout ? 1 : 0;
  }
  EXPECT_GT(lost, 150U);
  EXPECT_LT(lost, 250U);
}

TEST(FaultLayer, AKillCallsItsHookAtItsStepOnly) {
  std::vector<std::uint64_t> kills;
  auto faulty = layer({fault(FaultKind::kKill, 4, kToTheEnd)}, &kills);
  run(faulty, 4);
  EXPECT_TRUE(kills.empty());
  run(faulty, 5);
  ASSERT_EQ(kills.size(), 1U);
  EXPECT_EQ(kills[0], 4U);
}

TEST(FaultLayer, CoilFaultsReachTheModelWhileTheyAreActive) {
  auto coils = std::make_unique<Coils>();
  Coils& model = *coils;
  auto open = fault(FaultKind::kCoilOpen, 2, 4, 1);
  auto sag = fault(FaultKind::kSupplySag, 3, kToTheEnd, std::nullopt, 0.5);
  auto limit = fault(FaultKind::kCurrentLimit, 3, kToTheEnd, 0, 0.2);
  FaultLayer faulty(std::move(coils), {open, sag, limit}, hooks());
  std::vector<Signal> values(1);
  std::vector<std::uint8_t> written(1);
  const auto at = [&](std::uint64_t k) {
    OutputFrame out(values, written);
    faulty.output({k, 0, 1}, InputFrame({}), out);
  };
  at(0);
  EXPECT_EQ(model.conditions[1], CoilCondition{});
  at(2);
  EXPECT_TRUE(model.conditions[1].open);
  EXPECT_FALSE(model.conditions[0].open);
  at(3);
  EXPECT_TRUE(model.conditions[1].open);
  EXPECT_DOUBLE_EQ(model.conditions[0].supply_scale, 0.5);
  EXPECT_DOUBLE_EQ(model.conditions[1].supply_scale, 0.5);
  EXPECT_DOUBLE_EQ(model.conditions[0].current_limit_a, 0.2);
  at(4);
  EXPECT_FALSE(model.conditions[1].open) << "the open circuit ended at step 4";
}

TEST(FaultLayer, AFaultTheComponentCannotTakeIsRejectedWithItsIndex) {
  auto coil_on_sensor = fault(FaultKind::kCoilShort, 0, 1);
  coil_on_sensor.index = 3;
  try {
    layer({coil_on_sensor});
    FAIL() << "expected FaultRejected";
  } catch (const FaultRejected& rejected) {
    EXPECT_EQ(rejected.index(), 3U);
    EXPECT_NE(std::string(rejected.what()).find("drives no coils"), std::string::npos);
  }
  auto no_readings = fault(FaultKind::kSensorStuck, 0, 1);
  no_readings.topic = "test/echo";
  EXPECT_THROW(layer({no_readings}), FaultRejected);
  EXPECT_THROW(layer({fault(FaultKind::kSensorStuck, 0, 1, 4)}), FaultRejected);
  auto no_topic = fault(FaultKind::kTopicLoss, 0, 1);
  no_topic.topic = "test/none";
  EXPECT_THROW(layer({no_topic}), FaultRejected);
}

}  // namespace
}  // namespace maglev
