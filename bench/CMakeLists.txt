# Benchmarks (figures recorded in docs/benchmarks.md). Each has a cheap smoke run in the tests.
add_executable(maglev-bench-lockstep lockstep_bench.cpp)
target_link_libraries(maglev-bench-lockstep PRIVATE maglev_launcher maglev_runtime fmt::fmt)
target_compile_definitions(maglev-bench-lockstep PRIVATE MAGLEV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
maglev_warnings(maglev-bench-lockstep)
