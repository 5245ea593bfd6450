# What DDS-Security costs: match time and ping-pong round trip, unsecured against secured
# (clear, encrypted, rtps SIGN). docs/benchmarks.md "DDS-Security".
add_executable(maglev-bench-security security_bench.cpp)
target_include_directories(maglev-bench-security PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/security)
target_link_libraries(maglev-bench-security PRIVATE maglev_bench_support maglev_security
  maglev_launcher maglev_runtime maglev_idl fastrtps fmt::fmt)
target_compile_definitions(maglev-bench-security PRIVATE MAGLEV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
maglev_warnings(maglev-bench-security)
add_test(NAME bench_security_smoke COMMAND maglev-bench-security --smoke --domain 214)
set_tests_properties(bench_security_smoke PROPERTIES LABELS bench TIMEOUT 300)
# What security costs whole runs (steps/s, rig loop p50/p99, time to READY); Python harness.
add_test(NAME bench_secured_runs_smoke COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/secured_runs.py
  --smoke --domain 217)
set_tests_properties(bench_secured_runs_smoke PROPERTIES LABELS bench TIMEOUT 300 RUN_SERIAL TRUE
  ENVIRONMENT "MAGLEV_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
