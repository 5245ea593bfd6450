// maglev-group: hosts a group of a scenario's participants (maglev-run --group) in one process.
#include "maglev/participant/participant_main.hpp"

int main(int argc, char** argv) {
  return maglev::participant::participant_main(argc, argv, maglev::participant::kGroupProgram);
}
