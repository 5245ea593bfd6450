#pragma once
// What the process-level benchmarks share: running maglev-run on a scenario variant and
// reading its summary, and editing a scenario's text field by field.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace maglev::bench {

// Runs argv to its end, its output drained; throws naming `label` when it fails.
void run_to_end(const std::string& label, const std::vector<std::string>& argv);

// Reads a child's pipe until it closes (so the child never blocks on a full pipe).
void drain(int fd);

// Runs maglev-run on `text` (written to a temp file named after `label`) on `domain`, its
// output drained; returns its summary JSON. Throws when the run fails.
nlohmann::json run_scenario(const std::string& text, const std::string& label, bool fused,
                            std::uint32_t domain, const std::vector<std::string>& extra = {});

// The scenario text with the first `field: value` replaced (`lockstep { window_steps: … }`
// appended when a scenario has no window_steps). Throws when the field is missing.
std::string replace_field(std::string text, const std::string& field, const std::string& value);

// The text of a file (throws naming it when it cannot be read).
std::string read_text(const std::string& path);

}  // namespace maglev::bench
