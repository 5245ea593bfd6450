#pragma once
// What the security tests share: the shipped scenarios' plans (maggy_rig with a design file
// made for the test), a lab directory made from them, and Fast DDS's topic matching.

#include <fnmatch.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "maglev/scenario/scenario.hpp"
#include "maglev/security/access_policy.hpp"
#include "process_runner.hpp"

namespace maglev::security::test {

inline std::filesystem::path scenario_file(const std::string& name) {
  return std::filesystem::path(MAGLEV_SOURCE_DIR) / "scenarios" / (name + ".pbtxt");
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

inline scenario::LoadedScenario bogie_damped() {
  return scenario::load_scenario(scenario_file("bogie_damped"));
}

// scenarios/maggy_rig.pbtxt with its controller's design file made here (the plan builds the
// controller, which reads it): a 1 kHz V2 design, as the README's first rig run.
scenario::LoadedScenario maggy_rig(const maglev::testing::TempDir& temp);

// Fast DDS 2.9.1's matching of a permission's topic pattern (fnmatch, FNM_NOESCAPE).
inline bool matches(const std::vector<std::string>& patterns, const std::string& topic) {
  return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& pattern) {
    return fnmatch(pattern.c_str(), topic.c_str(), FNM_NOESCAPE) == 0;
  });
}

inline std::vector<std::string> publishers_of(const AccessPolicy& policy,
                                              const std::string& topic) {
  std::vector<std::string> names;
  for (const auto& identity : policy.identities)
    if (matches(identity.publish, topic)) names.push_back(identity.name);
  return names;
}

inline std::vector<std::string> subscribers_of(const AccessPolicy& policy,
                                               const std::string& topic) {
  std::vector<std::string> names;
  for (const auto& identity : policy.identities)
    if (matches(identity.subscribe, topic)) names.push_back(identity.name);
  return names;
}

}  // namespace maglev::security::test
