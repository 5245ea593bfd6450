#pragma once
// Scenario diagnostics: every problem found in a scenario file, with its position and the
// field it concerns, so that a user can fix them all in one edit.

#include <stdexcept>
#include <string>
#include <vector>

namespace maglev::scenario {

struct Diagnostic {
  std::string file;   // the scenario file as the user named it
  int line = 0;       // 1-based; 0: the file as a whole (no position)
  int column = 0;     // 1-based; 0 with line 0
  std::string field;  // e.g. `participant[0] "plant" bogie_plant.parameters.mass_kg`; may be empty
  std::string message;  // e.g. "expected a value > 0, got -64.4"
};

// `FILE:LINE:COL: FIELD: MESSAGE` (`FILE: ...` without a position, no `FIELD: ` without a field).
std::string format_diagnostic(const Diagnostic& diagnostic);

// Thrown by loading, validation, planning and the component factory. what() is one line per
// diagnostic.
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<Diagnostic> diagnostics);
  explicit ScenarioError(Diagnostic diagnostic);

  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace maglev::scenario
