# The Maggy shadow plant (issue 15): the magnet's model, its H-bridges and noise-free field
# sensors beside a run, predicting the readings and pulled back toward the rig's pose; a pure
# library (no DDS) and its unit tests. README "Model against rig".
file(GLOB maggy_shadow_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(maglev_maggy_shadow STATIC ${maggy_shadow_sources})
target_include_directories(maglev_maggy_shadow PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(maglev_maggy_shadow PUBLIC maglev_core maglev_maggy maglev_hbridge
  Eigen3::Eigen)
# The pose fit's small fixed-size solves inlined with -march=native (PUBLIC from maglev_maggy)
# trip GCC 12's false uninitialized warnings inside its AVX-512 intrinsics, as in controller/.
maggy_controller_warnings(maglev_maggy_shadow)

# Unit tests (build/tests/unit_maggy_shadow), from tests/unit/maggy_shadow/.
maglev_unit_test(unit_maggy_shadow maggy_shadow LIBS maglev_maggy_shadow maglev_field_sensors)
if(TARGET unit_maggy_shadow)
  maggy_controller_warnings(unit_maggy_shadow)
endif()
