# Sensor models: pure libraries (no DDS).
maglev_library(maglev_sensors ${CMAKE_CURRENT_SOURCE_DIR} DEPS maglev_core)
