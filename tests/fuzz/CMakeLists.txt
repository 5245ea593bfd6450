# libFuzzer targets (issue 12), built with clang, AddressSanitizer and UndefinedBehaviorSanitizer
# in a build directory of their own (scripts/fuzz configures build-fuzz/ with -DMAGLEV_FUZZ=ON).
# Every fuzz_NAME starts from tests/fuzz/corpus/NAME (committed seeds, including each crash
# input found so far). CTest runs each one for MAGLEV_FUZZ_SECONDS from that corpus.
set(MAGLEV_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzzer runs under ctest")
set(MAGLEV_FUZZ_WORK_DIR ${CMAKE_BINARY_DIR}/fuzz-work)

add_custom_target(maglev_fuzzers)

function(maglev_fuzzer name)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  maglev_warnings(fuzz_${name})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(maglev_fuzzers fuzz_${name})
  # New inputs go to a scratch corpus; the committed one is only read. A crash fails the test
  # and leaves its input in fuzz-work/NAME-crash-* (add it to the corpus with a regression test).
  set(scratch ${MAGLEV_FUZZ_WORK_DIR}/${name})
  add_test(NAME fuzz_${name}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
            $<TARGET_FILE:fuzz_${name}> -max_total_time=${MAGLEV_FUZZ_SECONDS} -timeout=20
            -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${MAGLEV_FUZZ_WORK_DIR}/${name}-
            ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300
    FIXTURES_REQUIRED fuzz_work)
  file(MAKE_DIRECTORY ${scratch})
endfunction()

add_test(NAME fuzz_work_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${MAGLEV_FUZZ_WORK_DIR})
set_tests_properties(fuzz_work_dir PROPERTIES FIXTURES_SETUP fuzz_work)

maglev_fuzzer(mcap maglev_mcap)
maglev_fuzzer(idl maglev_idl_dynamic)
maglev_fuzzer(cdr maglev_idl_dynamic)
maglev_fuzzer(rig_decoder maglev_rig)
maglev_fuzzer(numbers maglev_core)
maglev_fuzzer(scenario maglev_scenario)
