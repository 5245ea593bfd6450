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
maglev_unit_test(unit_mcap mcap LIBS maglev_mcap)
target_compile_definitions(unit_mcap PRIVATE MAGLEV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
