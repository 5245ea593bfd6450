// The scenario loader on arbitrary text, as maglev-run loads a file (parse, validate, plan, then
// build every model): a ScenarioError whose every diagnostic names a file and says what is
// wrong, or a loaded scenario. (No side effects: models read files, such as a controller's
// design file, only to check them.)
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "maglev/scenario/component_factory.hpp"
#include "maglev/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto loaded = maglev::scenario::parse_scenario(text, "fuzz.pbtxt");
    MAGLEV_FUZZ_CHECK(loaded.text == text, "the loaded text differs from the input");
    maglev::scenario::check_components(loaded, loaded.plan.names());
  } catch (const maglev::scenario::ScenarioError& error) {
    MAGLEV_FUZZ_CHECK(!error.diagnostics().empty(), "a scenario error without a diagnostic");
    for (const auto& diagnostic : error.diagnostics())
      MAGLEV_FUZZ_CHECK(!diagnostic.file.empty() && !diagnostic.message.empty(),
                        "a diagnostic without a file or a message");
  }
  return 0;
}
