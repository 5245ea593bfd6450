#pragma once
// How a run's recording is described and configured, from its scenario and settings (shared
// by the recorder process and the fused runner, so both write the same recording).

#include "maglev/participant/run_settings.hpp"
#include "maglev/recording/recording_writer.hpp"
#include "maglev/scenario/scenario.hpp"

namespace maglev::launcher {

// `plan` must contain the recorder (participant::effective_plan with recording on); topics are
// in the recorder's input order, which is the order of the participants' outputs.
recording::RecordingInfo recording_info(const scenario::LoadedScenario& loaded,
                                        const scenario::ScenarioPlan& plan,
                                        const participant::RunSettings& settings,
                                        const std::string& mode);

recording::RecordOptions record_options(const participant::RecordSettings& record);

}  // namespace maglev::launcher
