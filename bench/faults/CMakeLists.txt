# The fault matrix (docs/reliability.md): SIGKILL/SIGSTOP of each process kind at 40 % of a
# recorded run, under maglev-run and by hand; the smokes kill the controller once each way.
add_test(NAME bench_fault_matrix_smoke COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.py
  --smoke --domain 218)
add_test(NAME bench_fault_matrix_smoke_by_hand
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.py --smoke --by-hand --domain 219)
set_tests_properties(bench_fault_matrix_smoke bench_fault_matrix_smoke_by_hand PROPERTIES
  LABELS bench TIMEOUT 300 ENVIRONMENT "MAGLEV_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
