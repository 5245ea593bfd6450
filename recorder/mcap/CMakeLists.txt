# MCAP container files: writer, verifying reader, scan and recovery (https://mcap.dev/spec).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(ZLIB_PC REQUIRED IMPORTED_TARGET zlib)  # crc32: faster than our slicing-by-8

file(GLOB maglev_mcap_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(maglev_mcap STATIC ${maglev_mcap_sources})
target_include_directories(maglev_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(maglev_mcap PRIVATE PkgConfig::LZ4 PkgConfig::ZSTD PkgConfig::ZLIB_PC)
maglev_warnings(maglev_mcap)

# Unit tests (tests/unit/mcap); registered here so the library's folder owns its wiring.
file(GLOB unit_mcap_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/unit/mcap/*.cpp)
if(unit_mcap_sources)
  add_executable(unit_mcap ${unit_mcap_sources})
  set_target_properties(unit_mcap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(unit_mcap PRIVATE maglev_mcap GTest::gtest GTest::gtest_main)
  maglev_warnings(unit_mcap)
  add_test(NAME unit_mcap COMMAND unit_mcap)
  set_tests_properties(unit_mcap PROPERTIES LABELS unit TIMEOUT 300)
endif()
