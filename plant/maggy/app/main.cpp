// maglev-model: the levitating-magnet plant's physics as JSON (model_cli.hpp).
#include <iostream>
#include <string>
#include <vector>

#include "model_cli.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return maglev::maggy::run_model_cli(args, std::cout, std::cerr);
}
