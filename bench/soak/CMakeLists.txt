# The soak bench (docs/reliability.md, "Soak"): a long distributed run with RSS, threads, file
# descriptors and /dev/shm sampled; the smoke runs 10^5 steps of bogie_damped, sampled every
# second, and fails on growth beyond 20 MB after the warm-up or anything left behind.
add_test(NAME bench_soak_smoke COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/soak.py --smoke
  --domain 225)
set_tests_properties(bench_soak_smoke PROPERTIES LABELS bench TIMEOUT 300
  ENVIRONMENT "MAGLEV_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
