// maglev-design: the Maggy controller's design command (design_cli.hpp).
#include <iostream>
#include <string>
#include <vector>

#include "design_cli.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return maglev::maggy_controller::run_design_cli(args, std::cout, std::cerr);
}
