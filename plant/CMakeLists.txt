# Plant models: pure libraries (no DDS).
maglev_library(maglev_plant_bogie ${CMAKE_CURRENT_SOURCE_DIR} DEPS maglev_core Eigen3::Eigen)
