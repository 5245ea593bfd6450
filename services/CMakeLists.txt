# Pure models hosted by service processes.
maglev_library(maglev_amplifier ${CMAKE_CURRENT_SOURCE_DIR}/amplifier DEPS maglev_core)
maglev_library(maglev_controller ${CMAKE_CURRENT_SOURCE_DIR}/controller DEPS maglev_core Eigen3::Eigen)
