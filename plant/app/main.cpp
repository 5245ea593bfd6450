// maglev-plant: hosts one plant participant (bogie_plant or maggy_plant) of a scenario on DDS.
#include "maglev/participant/participant_main.hpp"

int main(int argc, char** argv) {
  return maglev::participant::participant_main(argc, argv, "maglev-plant",
                                               {"bogie_plant", "maggy_plant"});
}
