// maglev-plant: hosts one bogie_plant participant of a scenario on DDS.
#include "maglev/participant/participant_main.hpp"

int main(int argc, char** argv) {
  return maglev::participant::participant_main(argc, argv, "maglev-plant", {"bogie_plant"});
}
