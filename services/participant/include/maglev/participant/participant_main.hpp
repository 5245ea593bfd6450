#pragma once
// The whole main() of a participant process: parse the command line, load the scenario,
// build the named participant's component, host it on DDS until the run ends.
//
//   PROGRAM --scenario FILE --participant NAME [--domain N] [--run-id N] [--qos FILE]
//           [--log-level LEVEL]

#include <initializer_list>
#include <string_view>

namespace maglev::participant {

int participant_main(int argc, char** argv, std::string_view program,
                     std::initializer_list<std::string_view> accepted_kinds);

}  // namespace maglev::participant
