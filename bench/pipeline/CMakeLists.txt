# scripts/bench pipeline: bench/pipeline/run.sh drives the built programs under msk-launch on
# network-namespace hosts (root) and bench/pipeline/summarise.py prints the figures.
if(BUILD_TESTING OR MSK_BUILD_TESTS)
  # The phantom, 2 shards, a 10 s soak: the bench runs and prints valid JSON lines; no timing
  # thresholds. Exit 77 (skipped) when not root.
  add_test(NAME bench_pipeline_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../bus/check_json_lines.py --timeout 280
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh --quick --domain 171)
  set_tests_properties(bench_pipeline_quick PROPERTIES
    ENVIRONMENT "MSK_BUILD_DIR=${PROJECT_BINARY_DIR}"
    SKIP_RETURN_CODE 77
    TIMEOUT 300
    RUN_SERIAL TRUE
    LABELS "bench;netns")
endif()
