# The Maggy rig's 3-axis field sensors (TLE493D class): a pure library (no DDS) and its unit
# tests. docs/maggy-control.md.
add_library(maglev_field_sensors STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/field_sensor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/field_sensor_array.cpp)
target_include_directories(maglev_field_sensors PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(maglev_field_sensors PUBLIC maglev_core)
maglev_warnings(maglev_field_sensors)

# Unit tests (build/tests/unit_field_sensors), from tests/unit/field_sensors/.
file(GLOB field_sensor_test_sources CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/tests/unit/field_sensors/*.cpp)
if(field_sensor_test_sources)
  add_executable(unit_field_sensors ${field_sensor_test_sources})
  set_target_properties(unit_field_sensors PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(unit_field_sensors PRIVATE maglev_field_sensors GTest::gtest
    GTest::gtest_main)
  maglev_warnings(unit_field_sensors)
  add_test(NAME unit_field_sensors COMMAND unit_field_sensors)
  set_tests_properties(unit_field_sensors PROPERTIES LABELS unit TIMEOUT 300)
endif()
