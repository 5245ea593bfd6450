# The fault matrix (docs/reliability.md): SIGKILL/SIGSTOP of each process kind at 40 % of a
# recorded run under maglev-run; the smoke kills the controller once.
add_test(NAME bench_fault_matrix_smoke COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.py
  --smoke --domain 218)
set_tests_properties(bench_fault_matrix_smoke PROPERTIES LABELS bench TIMEOUT 300
  ENVIRONMENT "MAGLEV_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
