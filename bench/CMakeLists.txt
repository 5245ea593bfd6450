# Benchmarks (figures recorded in docs/benchmarks.md). Each has a cheap smoke run in the tests.
add_library(maglev_bench_support STATIC support/bench_support.cpp)
target_include_directories(maglev_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(maglev_bench_support PUBLIC maglev_launcher maglev_runtime nlohmann_json::nlohmann_json fmt::fmt)
maglev_warnings(maglev_bench_support)

add_executable(maglev-bench-lockstep lockstep_bench.cpp)
target_link_libraries(maglev-bench-lockstep PRIVATE maglev_bench_support maglev_launcher maglev_runtime fmt::fmt)
target_compile_definitions(maglev-bench-lockstep PRIVATE MAGLEV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
maglev_warnings(maglev-bench-lockstep)
add_test(NAME bench_lockstep_smoke COMMAND maglev-bench-lockstep --smoke --domain 211
  --group plant,sensors,amplifier)
set_tests_properties(bench_lockstep_smoke PROPERTIES LABELS bench TIMEOUT 300)
add_subdirectory(mcap)
add_subdirectory(maggy)
add_subdirectory(rig)
add_subdirectory(security)
add_subdirectory(faults)
add_subdirectory(soak)
add_subdirectory(scaling)
# The live server's cost (steps/s without and with --live and two viewers); Python + Node.
add_test(NAME bench_live_smoke COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/live/live_cost.py --smoke
  --domain 215)
set_tests_properties(bench_live_smoke PROPERTIES LABELS bench TIMEOUT 300
  ENVIRONMENT "MAGLEV_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
