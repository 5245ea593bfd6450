# How the cost grows (docs/benchmarks.md, "How the cost grows"): steps/s and CPU per step
# against the number of participants and the window, time to READY with simple discovery and
# a discovery server. The smoke runs 1 and 3 sensor participants for 0.4 s.
add_test(NAME bench_scaling_smoke COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scaling.py --smoke
  --domain 221)
set_tests_properties(bench_scaling_smoke PROPERTIES LABELS bench TIMEOUT 300
  ENVIRONMENT "MAGLEV_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
