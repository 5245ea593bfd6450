# Recordings of runs (MCAP) and the recorder, recording tool and replay processes.
maglev_library(maglev_recording ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS maglev_mcap maglev_runtime maglev_idl_dynamic nlohmann_json::nlohmann_json)
maglev_executable(maglev-recorder ${CMAKE_CURRENT_SOURCE_DIR}/../app/recorder_main.cpp
  maglev_recording maglev_launcher maglev_participant)
maglev_executable(maglev-rec ${CMAKE_CURRENT_SOURCE_DIR}/../app/rec_main.cpp maglev_recording maglev_launcher)
maglev_executable(maglev-replay ${CMAKE_CURRENT_SOURCE_DIR}/../app/replay_main.cpp maglev_recording maglev_participant)
maglev_executable(maglev-calibrate ${CMAKE_CURRENT_SOURCE_DIR}/../app/calibrate_main.cpp maglev_recording maglev_launcher)
