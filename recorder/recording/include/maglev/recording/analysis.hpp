#pragma once
// What maglev-rec computes from recordings: CSV export, field-by-field differences, and the
// end-of-run summary recomputed from the recorded samples.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "maglev/recording/recording.hpp"

namespace maglev::recording {

// The SI unit a field name declares by its suffix ("z_m" -> "m", "alpha_rate_rad_s" ->
// "rad/s"), or "" when it declares none.
std::string unit_of(const std::string& field_path);

// One row per sample of `topic`: time_s, then one column per IDL field (arrays flattened as
// gap_m[0]…, nested structs as stamp.step), the unit in the header ("z_m [m]").
// Returns the number of rows written.
std::size_t export_csv(const Recording& recording, const std::string& topic, std::ostream& out);

struct FieldDifference {
  std::string field;
  double max_abs_difference = 0.0;
  std::optional<std::uint64_t> first_step;  // first step where it differs beyond the tolerance
};

struct TopicDifference {
  std::string topic;
  std::uint64_t samples_compared = 0;
  std::uint64_t only_in_a = 0;  // steps present in one recording only
  std::uint64_t only_in_b = 0;
  std::optional<std::uint64_t> first_step;  // first step with any difference
  std::vector<FieldDifference> fields;      // every field, in declaration order
  bool equal() const { return !first_step && only_in_a == 0 && only_in_b == 0; }
};

struct DiffReport {
  std::vector<TopicDifference> topics;
  std::vector<std::string> problems;  // topics missing from one side, types that differ
  bool equal() const;
};

// Compares samples step by step (the stamp's run id is not compared: re-runs may use others).
// Numbers differ when |a − b| > tolerance; text and flags when they are not identical.
DiffReport diff(const Recording& a, const Recording& b, const std::vector<std::string>& topics,
                double tolerance);

// The launcher's result schema (steps, sim_time_s, wall_time_s, digest, participants,
// metrics), recomputed from the recorded samples: the same numbers the run printed.
nlohmann::json summary_from_recording(const Recording& recording);

}  // namespace maglev::recording
