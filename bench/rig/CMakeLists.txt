# maglev-bench-rig: latency from a rig record arriving on the serial line to its command
# packet leaving it (bridge → DDS → controller → DDS → bridge), with the emulator.
# docs/benchmarks.md, "Rig in the loop".
add_executable(maglev-bench-rig ${CMAKE_CURRENT_SOURCE_DIR}/rig_bench.cpp)
target_link_libraries(maglev-bench-rig PRIVATE maglev_bench_support maglev_launcher maglev_runtime
  nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(maglev-bench-rig PRIVATE MAGLEV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
maglev_warnings(maglev-bench-rig)
# Real time: alone, like the rig's integration tests.
add_test(NAME bench_rig_smoke COMMAND maglev-bench-rig --smoke --shadow --domain 213)
set_tests_properties(bench_rig_smoke PROPERTIES LABELS bench TIMEOUT 300 RUN_SERIAL TRUE)
