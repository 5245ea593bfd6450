// maglev-security: the lab's DDS-Security files (security_cli.cpp; README "DDS-Security").
//
//   maglev-security init DIR --scenario FILE [--days N] [--not-before T] [--not-after T]
//                            [--lab LABEL] [--force]
//   maglev-security update DIR --scenario FILE
//   maglev-security check DIR [--participant NAME]
#include <iostream>

#include "maglev/participant/guarded_main.hpp"
#include "security_cli.hpp"

int main(int argc, char** argv) {
  return maglev::participant::guarded_main("maglev-security", [&] {
    return maglev::security_cli::run(argc, argv, std::cout, std::cerr);
  });
}
