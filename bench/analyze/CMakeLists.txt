# scripts/bench analyze: bench/analyze/run.sh drives msk-analyze (and through it msk-launch and
# the services) on one host.
if(BUILD_TESTING OR MSK_BUILD_TESTS)
  # The phantom's walk: the bench runs and prints valid JSON lines; no timing thresholds.
  add_test(NAME bench_analyze_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../bus/check_json_lines.py --timeout 280
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh --quick --domain 183)
  set_tests_properties(bench_analyze_quick PROPERTIES ENVIRONMENT "MSK_BUILD_DIR=${PROJECT_BINARY_DIR}" TIMEOUT 300
                       LABELS "bench")
endif()
