# The Maggy rig's H-bridge solenoid drivers: a pure library (no DDS) and its unit tests.
# docs/maggy-control.md.
add_library(maglev_hbridge STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/hbridge_amplifier.cpp)
target_include_directories(maglev_hbridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# maglev_amplifier: the bogie's RlCoil (exact R-L step and current limit), reused.
target_link_libraries(maglev_hbridge PUBLIC maglev_core maglev_amplifier)
maglev_warnings(maglev_hbridge)

# Unit tests (build/tests/unit_hbridge), from tests/unit/hbridge/.
file(GLOB hbridge_test_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/unit/hbridge/*.cpp)
if(hbridge_test_sources)
  add_executable(unit_hbridge ${hbridge_test_sources})
  set_target_properties(unit_hbridge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(unit_hbridge PRIVATE maglev_hbridge GTest::gtest GTest::gtest_main)
  maglev_warnings(unit_hbridge)
  add_test(NAME unit_hbridge COMMAND unit_hbridge)
  set_tests_properties(unit_hbridge PROPERTIES LABELS unit TIMEOUT 300)
endif()
