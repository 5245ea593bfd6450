# Where a run's processes and DDS traffic go: settings, addresses, interfaces (no DDS in it).
maglev_library(maglev_deployment ${CMAKE_CURRENT_SOURCE_DIR}/deployment)
# The registry of model kinds and signal types (filled by rigs/, cmake/registry.cmake).
maglev_library(maglev_registry ${CMAKE_CURRENT_SOURCE_DIR}/registry
  DEPS maglev_core maglev_scenario_proto maglev_idl fastrtps fastcdr nlohmann_json::nlohmann_json fmt::fmt)
# Scenario loading, validation, plan and component factory (shared by every process).
maglev_library(maglev_scenario ${CMAKE_CURRENT_SOURCE_DIR}/scenario DEPS maglev_core maglev_registry maglev_deployment maglev_scenario_proto maglev_recording spdlog::spdlog)

# Every executable's command line on CLI11: options, range-checked numbers, --help, bad-option
# errors (maglev/runtime/cli.hpp; no DDS, so the tools without a DDS participant link it too).
maglev_library(maglev_cli ${CMAKE_CURRENT_SOURCE_DIR}/runtime/cli DEPS CLI11::CLI11)

# The DDS runtime: codecs (model <-> IDL), participant host, QoS, CLI, process helpers.
set(MAGLEV_QOS_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/runtime/qos/maglev_qos.xml)
configure_file(${MAGLEV_QOS_SOURCE} ${CMAKE_BINARY_DIR}/share/maglev/maglev_qos.xml COPYONLY)
# The version recordings and logs carry: `git describe` at build time, on every build.
set(MAGLEV_VERSION_SOURCE ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(maglev_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${MAGLEV_VERSION_SOURCE}
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${MAGLEV_VERSION_SOURCE}
  COMMENT "Version from git describe" VERBATIM)
maglev_library(maglev_runtime ${CMAKE_CURRENT_SOURCE_DIR}/runtime
  DEPS maglev_core maglev_registry maglev_deployment maglev_security maglev_idl maglev_cli spdlog::spdlog
  fastrtps fastcdr Threads::Threads)
target_sources(maglev_runtime PRIVATE ${MAGLEV_VERSION_SOURCE})
add_dependencies(maglev_runtime maglev_version_source)
target_compile_definitions(maglev_runtime PRIVATE MAGLEV_SOURCE_QOS_FILE="${MAGLEV_QOS_SOURCE}")

# What every participant process shares (main, run settings).
maglev_library(maglev_participant ${CMAKE_CURRENT_SOURCE_DIR}/participant
  DEPS maglev_runtime maglev_scenario)
maglev_library(maglev_clock ${CMAKE_CURRENT_SOURCE_DIR}/clock DEPS maglev_runtime)
maglev_library(maglev_launcher ${CMAKE_CURRENT_SOURCE_DIR}/launcher
  DEPS maglev_runtime maglev_scenario maglev_participant maglev_recording fmt::fmt)

# Executables (build/bin/).
# The participant hosts: each runs any kind a rig registers with its name (plant, sensors, …).
foreach(role plant sensors amplifier controller group)
  maglev_executable(maglev-${role} ${CMAKE_CURRENT_SOURCE_DIR}/participant/app/${role}_main.cpp
    maglev_participant)
endforeach()
maglev_executable(maglev-clock ${CMAKE_CURRENT_SOURCE_DIR}/clock/app/main.cpp maglev_clock maglev_participant)
maglev_executable(maglev-run ${CMAKE_CURRENT_SOURCE_DIR}/launcher/app/main.cpp maglev_launcher maglev_participant)
target_sources(maglev-run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/launcher/app/progress_line.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/launcher/app/supervisor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/launcher/app/live_option.cpp)
# --live: maglev-live's address is checked before anything starts (services/live).
target_link_libraries(maglev-run PRIVATE maglev_live)
