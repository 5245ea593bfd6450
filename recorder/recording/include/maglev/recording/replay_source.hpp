#pragma once
// A component that republishes recorded samples: at step k, each of its topics gets the
// recording's step-k sample. Each sample is checked to survive decoding and re-encoding
// through this build's types byte for byte, so what it publishes (under the recording's run
// id) is exactly what was recorded.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "maglev/core/component.hpp"

namespace maglev::recording {

struct ReplayConfig {
  std::filesystem::path file;
  std::vector<std::string> topics;
  std::uint32_t period_steps = 1;  // must equal every topic's recorded period
  std::int64_t base_step_ns = 0;   // must equal the recording's
  std::uint32_t run_id = 0;        // must equal the recording's (byte-identical samples)
};

class ReplaySource final : public Component {
 public:
  // Throws std::invalid_argument naming what does not match (file, topic, period, step, run
  // id, a type that differs from this build's).
  explicit ReplaySource(const ReplayConfig& config);
  // Its ports (one output per topic, of its recorded type): reads the recording's summary and
  // checks it as the constructor does, without loading the samples.
  static PortList ports(const ReplayConfig& config);
  void output(const StepContext& ctx, const InputFrame& in, OutputFrame& out) override;
  std::int64_t last_step() const { return last_step_; }

 private:
  std::vector<std::map<std::uint64_t, Signal>> samples_;  // per output: step -> sample
  std::vector<std::string> topics_;
  std::filesystem::path file_;
  std::int64_t last_step_ = -1;
};

}  // namespace maglev::recording
