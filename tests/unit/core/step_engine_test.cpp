#include "maglev/core/step_engine.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "maglev/bogie/signals.hpp"

namespace maglev {
namespace {

// Counts its steps; output = number of steps done so far (as CoilVoltages[0]), plus the value
// of its input (GapReadings gap[0]) when it has one.
class Probe final : public Component {
 public:
  explicit Probe(bool with_input, Feedthrough feedthrough = Feedthrough::kDirect) {
    if (with_input) in_ = declare_input<GapReadings>("probe/in", feedthrough);
    has_input_ = with_input;
    feedthrough_ = feedthrough;
    out_ = declare_output<CoilVoltages>("probe/out");
  }
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override {
    CoilVoltages v;
    v.voltage_v[0] = static_cast<double>(outputs_);
    v.voltage_v[1] = static_cast<double>(ctx.time_ns);
    if (has_input_ && feedthrough_ == Feedthrough::kDirect) v.voltage_v[2] = in.get(in_).gap_m[0];
    ++outputs_;
    out.set(out_, v);
  }
  void advance(const StepContext&, const InputFrame& in) override {
    if (has_input_) advanced_with.push_back(in.get(in_).gap_m[0]);
    ++advances;
  }
  int advances = 0;
  std::vector<double> advanced_with;

 private:
  InputPort<GapReadings> in_{0};
  OutputPort<CoilVoltages> out_{0};
  bool has_input_ = false;
  Feedthrough feedthrough_ = Feedthrough::kDirect;
  int outputs_ = 0;
};

GapReadings reading(double value) {
  GapReadings r;
  r.gap_m[0] = value;
  return r;
}

struct Published {
  std::uint64_t step;
  double count;
  double time_ns;
  double input;
};

TEST(StepEngine, RunsOnlyGrantedSteps) {
  Probe probe(false);
  std::vector<Published> published;
  StepEngine engine(
      probe, {1000, 1, 9, {}}, [&](std::size_t, const StepContext& ctx, const Signal& v) {
        const auto& c = v.get<CoilVoltages>();
        published.push_back({ctx.step, c.voltage_v[0], c.voltage_v[1], c.voltage_v[2]});
      });
  EXPECT_EQ(engine.run(), 0u);
  EXPECT_TRUE(engine.blocked_on_grant());
  engine.grant_through(3);
  engine.run();
  ASSERT_EQ(published.size(), 4u);
  EXPECT_EQ(engine.completed_step(), 3);
  EXPECT_EQ(published[3].step, 3u);
  EXPECT_DOUBLE_EQ(published[3].time_ns, 3000.0);
  EXPECT_EQ(engine.waiting_for(), "grant for step 4");
  engine.grant_through(100);
  engine.run();
  EXPECT_TRUE(engine.finished());
  EXPECT_EQ(engine.completed_step(), 9);
  EXPECT_EQ(published.size(), 10u);
}

TEST(StepEngine, SlowConsumerTakesTheLatestProducerSample) {
  // Consumer period 1 reading a producer of period 5: step k uses the sample of floor(k/5)*5.
  Probe probe(true);
  std::vector<double> inputs;
  StepEngine engine(probe, {1, 1, 11, {5}}, [&](std::size_t, const StepContext&, const Signal& v) {
    inputs.push_back(v.get<CoilVoltages>().voltage_v[2]);
  });
  engine.grant_through(11);
  engine.push_input(0, 0, reading(100));
  engine.run();
  EXPECT_EQ(inputs.size(), 5u);  // steps 0..4 use sample 0, step 5 waits for sample 5
  EXPECT_EQ(engine.waiting_for(), "input 'probe/in' step 5");
  engine.push_input(0, 5, reading(105));
  engine.push_input(0, 10, reading(110));
  engine.run();
  ASSERT_EQ(inputs.size(), 12u);
  EXPECT_DOUBLE_EQ(inputs[4], 100);
  EXPECT_DOUBLE_EQ(inputs[5], 105);
  EXPECT_DOUBLE_EQ(inputs[9], 105);
  EXPECT_DOUBLE_EQ(inputs[10], 110);
  EXPECT_DOUBLE_EQ(inputs[11], 110);
}

TEST(StepEngine, PeriodSetsActiveStepsAndCompletion) {
  Probe probe(false);
  std::vector<std::uint64_t> steps;
  StepEngine engine(probe, {10, 4, 9, {}}, [&](std::size_t, const StepContext& ctx, const Signal&) {
    steps.push_back(ctx.step);
  });
  engine.grant_through(4);
  engine.run();
  EXPECT_EQ(steps, (std::vector<std::uint64_t>{0, 4}));
  EXPECT_EQ(engine.completed_step(), 7);  // nothing to do until step 8
  engine.grant_through(9);
  engine.run();
  EXPECT_EQ(steps, (std::vector<std::uint64_t>{0, 4, 8}));
  EXPECT_EQ(engine.completed_step(), 9);  // capped at the final step
  EXPECT_TRUE(engine.finished());
}

TEST(StepEngine, NoFeedthroughInputPublishesBeforeItArrives) {
  // A plant: publishes y_k from its state, then needs u_k to advance.
  Probe plant(true, Feedthrough::kNone);
  int published = 0;
  StepEngine engine(plant, {1, 1, 2, {1}},
                    [&](std::size_t, const StepContext&, const Signal&) { ++published; });
  engine.grant_through(2);
  engine.run();
  EXPECT_EQ(published, 1);
  EXPECT_EQ(plant.advances, 0);
  EXPECT_EQ(engine.completed_step(), -1);
  engine.push_input(0, 0, reading(7));
  engine.run();
  EXPECT_EQ(published, 2);  // advanced step 0, published step 1, waits for u_1
  EXPECT_EQ(plant.advanced_with, (std::vector<double>{7}));
  EXPECT_EQ(engine.completed_step(), 0);
}

TEST(StepEngine, RejectsBrokenSampleStreams) {
  Probe probe(true);
  StepEngine engine(probe, {1, 1, 20, {5}}, [](std::size_t, const StepContext&, const Signal&) {});
  engine.push_input(0, 0, reading(1));
  EXPECT_THROW(engine.push_input(0, 0, reading(1)), ProtocolError);      // repeated step
  EXPECT_THROW(engine.push_input(0, 7, reading(1)), ProtocolError);      // not a multiple of 5
  EXPECT_THROW(engine.push_input(0, 5, CoilVoltages{}), ProtocolError);  // wrong signal type
  engine.push_input(0, 10, reading(1));                                  // step 5 skipped
  engine.grant_through(20);
  EXPECT_THROW(engine.run(), ProtocolError);  // step 5 needs sample 5, but the next is 10
}

class Silent final : public Component {
 public:
  Silent() { declare_output<CoilVoltages>("silent/out"); }
  void output(const StepContext&, const InputFrame&, OutputFrame&) override {}
};

TEST(StepEngine, ASampleItNeverReadsMayComeLate) {
  // Consumer period 5 on a producer of period 1 reads samples 0, 5, 10: the rig bridge sends
  // sample 5 before 1..4 (the freshest record of a burst first).
  Probe probe(true);
  std::vector<double> inputs;
  StepEngine engine(probe, {1, 5, 14, {1}}, [&](std::size_t, const StepContext&, const Signal& v) {
    inputs.push_back(v.get<CoilVoltages>().voltage_v[2]);
  });
  engine.grant_through(14);
  engine.push_input(0, 0, reading(100));
  engine.push_input(0, 5, reading(105));
  for (std::uint64_t late = 1; late < 5; ++late)
    EXPECT_NO_THROW(engine.push_input(0, late, reading(1)));
  engine.run();
  EXPECT_NO_THROW(engine.push_input(0, 6, reading(1)));  // in order, unread: queued and passed over
  engine.push_input(0, 10, reading(110));
  EXPECT_NO_THROW(engine.push_input(0, 9, reading(1)));  // late, never read
  engine.run();
  EXPECT_EQ(inputs, (std::vector<double>{100, 105, 110}));
  // A sample it does read must not come late.
  Probe strict(true);
  StepEngine second(strict, {1, 5, 14, {1}}, [](std::size_t, const StepContext&, const Signal&) {});
  second.push_input(0, 6, reading(1));
  EXPECT_THROW(second.push_input(0, 5, reading(1)), ProtocolError);
  EXPECT_THROW(second.push_input(0, 0, reading(1)), ProtocolError);
}

TEST(StepEngine, AnOutputThatIsNotSetIsAnError) {
  Silent silent;
  StepEngine engine(silent, {1, 1, 0, {}}, [](std::size_t, const StepContext&, const Signal&) {});
  engine.grant_through(0);
  EXPECT_THROW(engine.run(), std::logic_error);
}

}  // namespace
}  // namespace maglev

namespace maglev {
namespace {

// A real-time engine (it skips what never came) over steps 0..20, all granted, listing the
// steps it published.
struct SkippingRun {
  static StepEngineConfig config() {
    StepEngineConfig c{1, 1, 20, {1}};
    c.skip_missing_steps = true;
    return c;
  }
  explicit SkippingRun(Component& component)
      : engine(component, config(), [this](std::size_t, const StepContext& ctx, const Signal&) {
          steps.push_back(ctx.step);
        }) {
    engine.grant_through(20);
  }
  std::vector<std::uint64_t> steps;
  StepEngine engine;
};

TEST(StepEngine, RealTimeSkipsStepsWhoseSamplesNeverCame) {
  Probe probe(true);
  SkippingRun run(probe);
  auto& [steps, engine] = run;
  engine.push_input(0, 0, reading(1));
  engine.push_input(0, 1, reading(1));
  engine.push_input(0, 4, reading(1));  // 2 and 3 lost on the line
  engine.run();
  EXPECT_EQ(steps, (std::vector<std::uint64_t>{0, 1, 4}));
  EXPECT_EQ(engine.skipped_steps(), 2u);
  EXPECT_EQ(engine.completed_step(), 4);
}

// An input without feedthrough is read only to advance, after the step's output: a sample lost
// there (step 2's, found missing once step 4's comes) skips the advance too, instead of
// failing the run (a shadow beside the rig missed one of its duties).
TEST(StepEngine, RealTimeSkipsAnAdvanceWhoseSampleNeverCame) {
  Probe probe(true, Feedthrough::kNone);
  SkippingRun run(probe);
  auto& [steps, engine] = run;
  engine.push_input(0, 0, reading(10));
  engine.push_input(0, 1, reading(11));
  engine.run();  // step 2's output is published; its advance waits for its sample
  EXPECT_EQ(steps, (std::vector<std::uint64_t>{0, 1, 2}));
  engine.push_input(0, 4, reading(14));  // 2 and 3 lost
  EXPECT_NO_THROW(engine.run());
  EXPECT_EQ(steps, (std::vector<std::uint64_t>{0, 1, 2, 4, 5}));
  EXPECT_EQ(probe.advanced_with, (std::vector<double>{10, 11, 14}));
  EXPECT_EQ(engine.skipped_steps(), 2u);
  EXPECT_EQ(engine.completed_step(), 4);
  // Without skipping (lockstep), the same loss is a protocol error.
  Probe strict(true, Feedthrough::kNone);
  StepEngine lockstep(strict, {1, 1, 20, {1}},
                      [](std::size_t, const StepContext&, const Signal&) {});
  lockstep.grant_through(20);
  lockstep.push_input(0, 0, reading(10));
  lockstep.run();
  lockstep.push_input(0, 2, reading(12));
  EXPECT_THROW(lockstep.run(), ProtocolError);
}

}  // namespace
}  // namespace maglev
