# Unit tests (maglev_unit_test, top-level CMakeLists.txt); the libraries in folders of their
# own register theirs next to the library.
maglev_unit_test(unit_core core LIBS maglev_core)
maglev_unit_test(unit_plant plant LIBS maglev_plant_bogie)
maglev_unit_test(unit_sensors sensors LIBS maglev_sensors)
maglev_unit_test(unit_amplifier amplifier LIBS maglev_amplifier)
maglev_unit_test(unit_controller controller LIBS maglev_controller)
maglev_unit_test(unit_scenario scenario LIBS maglev_scenario maglev_rig_bogie maglev_participant)
if(TARGET unit_scenario)
  target_compile_definitions(unit_scenario PRIVATE MAGLEV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
maglev_unit_test(unit_runtime runtime LIBS maglev_runtime)

# Integration tests: real processes and DDS participants, started from build/bin.
add_library(maglev_test_process STATIC integration/process_runner.cpp)
target_include_directories(maglev_test_process PUBLIC integration)
target_link_libraries(maglev_test_process PUBLIC maglev_launcher nlohmann_json::nlohmann_json)
target_compile_definitions(maglev_test_process PRIVATE MAGLEV_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  MAGLEV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
maglev_warnings(maglev_test_process)

# Extra arguments are further CTest properties of every case (e.g. RUN_SERIAL TRUE).
function(maglev_integration_test name source)
  add_executable(${name} ${source})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE maglev_test_process GTest::gtest GTest::gtest_main)
  maglev_warnings(${name})
  # One CTest entry per test case, so cases can run in parallel and fail one by one.
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS integration TIMEOUT 300 ${ARGN})
endfunction()
include(GoogleTest)
maglev_integration_test(integration_lockstep integration/lockstep_test.cpp)
maglev_integration_test(integration_fault integration/fault_test.cpp)
maglev_integration_test(integration_fault_scenario integration/fault_scenario_test.cpp)
maglev_integration_test(integration_calibrate integration/calibrate_test.cpp)
maglev_integration_test(integration_group integration/group_test.cpp)
maglev_integration_test(integration_recording integration/recording_test.cpp)
target_link_libraries(integration_recording PRIVATE maglev_mcap)
maglev_unit_test(unit_recording recording LIBS maglev_recording)
maglev_integration_test(integration_maggy integration/maggy_test.cpp)
maglev_unit_test(unit_rig rig LIBS maglev_rig maglev_rig_emulator maglev_rig_io maglev_maggy_controller)
# Real time against the emulated rig: run alone, so the rest of the suite does not load the
# two cores while the emulator keeps its 5 kHz.
maglev_integration_test(integration_rig integration/rig_test.cpp RUN_SERIAL TRUE)
target_link_libraries(integration_rig PRIVATE maglev_core)
maglev_integration_test(integration_reproduction integration/reproduction_test.cpp)
# Isolated launches, transport profiles, several hosts (network namespaces the test makes).
maglev_integration_test(integration_deployment integration/deployment_test.cpp)
target_sources(integration_deployment PRIVATE integration/test_hosts.cpp)

# Hostile inputs (issue 12): the generated fuzz seeds, and the tools run on crafted recordings.
add_executable(maglev-fuzz-corpus ${CMAKE_SOURCE_DIR}/tests/fuzz/make_corpus.cpp)
target_include_directories(maglev-fuzz-corpus PRIVATE ${CMAKE_SOURCE_DIR}/tests/fuzz)
target_link_libraries(maglev-fuzz-corpus PRIVATE maglev_mcap maglev_idl_dynamic maglev_rig maglev_cli)
maglev_warnings(maglev-fuzz-corpus)
# Bad numbers on every executable's command line (issue 12, row 11): usage errors, exit 4.
maglev_integration_test(integration_bad_numbers integration/bad_numbers_test.cpp)
# Every executable of build/bin: --help on stdout, an unknown option named on stderr (CLI11).
maglev_integration_test(integration_usage integration/usage_test.cpp)
maglev_integration_test(integration_hostile_files integration/hostile_files_test.cpp)
target_include_directories(integration_hostile_files PRIVATE ${CMAKE_SOURCE_DIR}/tests/fuzz)
target_link_libraries(integration_hostile_files PRIVATE maglev_mcap)
# Watching runs live: Foxglove's client and headless Chromium against real runs (Node packages
# and Debian's chromium from scripts/setup). Serial: the browser and ten viewers load the cores.
maglev_integration_test(integration_live integration/live_test.cpp RUN_SERIAL TRUE)
# The docker/ deployment (docker/README.md): builds the image from this build and runs
# docker/compose.yml (the bogie loop, then with a discovery server) and docker/compose.rig.yml
# (against the rig emulator) on a real Docker daemon, starting one when none answers. Needs
# root (skipped otherwise). Alone: the image build loads both cores and the rig run is real time.
foreach(mode bogie rig)
  add_test(NAME docker_compose_${mode}
    COMMAND ${CMAKE_SOURCE_DIR}/tests/docker/compose_test.sh ${mode} ${CMAKE_BINARY_DIR})
  set_tests_properties(docker_compose_${mode} PROPERTIES LABELS "integration;docker"
    TIMEOUT 1200 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endforeach()
# DDS-Security on real runs, and intruders as processes of their own (maglev-test-intruder).
add_executable(maglev-test-intruder integration/intruder_main.cpp)
target_link_libraries(maglev-test-intruder PRIVATE maglev_runtime maglev_idl nlohmann_json::nlohmann_json)
maglev_warnings(maglev-test-intruder)
maglev_integration_test(integration_security integration/security_test.cpp)
add_dependencies(integration_security maglev-test-intruder)
