// maglev-model: the levitating-magnet plant's physics as JSON (model_cli.hpp).
//
//   maglev-model COMMAND [--scenario FILE | --params V2|V4 ...] [options]
//
// With --scenario, the plant's parameter set and model options come from the scenario's
// maggy_plant participant; options given as well override them.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "maglev/scenario/maggy_cli_args.hpp"
#include "maglev/scenario/scenario.hpp"
#include "model_cli.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] != "--scenario") continue;
    try {
      const std::string path = args[i + 1];
      const auto loaded = maglev::scenario::load_scenario(path, maglev::scenario::PlanMode::kSkip);
      auto derived = maglev::scenario::maggy_plant_cli_args(
          maglev::scenario::only_maggy_plant(loaded.scenario, path));
      args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
      // Explicit options win: drop the derived ones they name.
      for (std::size_t j = 0; j + 1 < derived.size();) {
        if (std::find(args.begin(), args.end(), derived[j]) != args.end())
          derived.erase(derived.begin() + static_cast<long>(j),
                        derived.begin() + static_cast<long>(j) + 2);
        else
          j += 2;
      }
      // After the command word, which model_cli expects first.
      args.insert(args.empty() ? args.end() : args.begin() + 1, derived.begin(), derived.end());
    } catch (const std::exception& error) {
      std::cerr << "maglev-model: " << error.what() << "\n";
      return 2;
    }
    break;
  }
  return maglev::maggy::run_model_cli(args, std::cout, std::cerr);
}
