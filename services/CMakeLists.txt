# Pure models hosted by service processes.
maglev_library(maglev_amplifier ${CMAKE_CURRENT_SOURCE_DIR}/amplifier DEPS maglev_core)
maglev_library(maglev_controller ${CMAKE_CURRENT_SOURCE_DIR}/controller DEPS maglev_core Eigen3::Eigen)
# Scenario loading, validation, plan and component factory (shared by every process).
maglev_library(maglev_scenario ${CMAKE_CURRENT_SOURCE_DIR}/scenario DEPS maglev_core maglev_scenario_proto maglev_plant_bogie maglev_sensors maglev_amplifier maglev_controller)
