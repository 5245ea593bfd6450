# Benchmarks (figures recorded in docs/benchmarks.md). Each has a cheap smoke run in the tests.
add_executable(maglev-bench-lockstep lockstep_bench.cpp)
target_link_libraries(maglev-bench-lockstep PRIVATE maglev_launcher maglev_runtime fmt::fmt)
target_compile_definitions(maglev-bench-lockstep PRIVATE MAGLEV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
maglev_warnings(maglev-bench-lockstep)
add_test(NAME bench_lockstep_smoke COMMAND maglev-bench-lockstep --smoke --domain 211)
set_tests_properties(bench_lockstep_smoke PROPERTIES LABELS bench TIMEOUT 300)
add_subdirectory(mcap)
add_subdirectory(maggy)
