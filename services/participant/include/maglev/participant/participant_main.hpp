#pragma once
// The whole main() of a participant process: parse the command line, load the scenario,
// build the named participant's component, host it on DDS until the run ends.
//
//   PROGRAM --scenario FILE --participant NAME [run options: add_run_options]

#include <optional>
#include <string>
#include <string_view>

#include "maglev/participant/run_settings.hpp"

namespace maglev::participant {

struct ParticipantOptions {
  std::string scenario;
  std::string participant;
  RunOptions run;
  // This process only (a rig PC with cores to spare): --cpus LIST, --rt-priority P.
  std::optional<std::string> cpus;
  std::optional<long long> rt_priority;
};

// --scenario FILE, --participant NAME (required unless a program has another mode), --cpus,
// --rt-priority and the run options.
void add_participant_options(CLI::App& app, ParticipantOptions& options, bool required = true);

// Applies --cpus and --rt-priority to this process, before it starts any thread (every thread
// it makes inherits them). Throws runtime::UsageError saying what the kernel refused.
void apply_scheduling(const ParticipantOptions& options);

// The executable that hosts a group of participants (process_layout.hpp).
inline constexpr std::string_view kGroupProgram = "maglev-group";

// What a participant process's exit code says (the footer of its usage).
inline constexpr const char* kParticipantExitCodes =
    "Exit codes: 0 run complete, 1 failed, 2 aborted (another participant failed), 3 timeout,\n"
    "4 bad usage or scenario (nothing started), 130 interrupted.";

// Hosts the participant `options` name, whose kind is registered with `program` as its
// executable (services/registry), until the run ends; returns the exit code.
int run_participant(const ParticipantOptions& options, std::string_view program);

// What `program` hosts, from the registry: "Hosts one participant of a scenario on DDS: a
// bogie_plant, maggy_plant or ball_plant." (the first line of its usage).
std::string participant_description(std::string_view program);

// main(): the command line (--help, bad options), then run_participant.
int participant_main(int argc, char** argv, std::string_view program);

}  // namespace maglev::participant
