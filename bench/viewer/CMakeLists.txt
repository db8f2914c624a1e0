# msk-bench-viewer: the viewer bridge's added latency against a plain bus reader, and a served
# scene for the page's frame rate in a headless browser (scripts/bench viewer). The JSON-line,
# stats and endpoint helpers are the bus benchmark's (bench/bus), compiled in here.
find_package(CLI11 REQUIRED)
set(MSK_BENCH_BUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../bus)
add_executable(msk-bench-viewer main.cpp latency_bench.cpp frame_feed.cpp ${MSK_BENCH_BUS_DIR}/json_line.cpp
  ${MSK_BENCH_BUS_DIR}/stats.cpp ${MSK_BENCH_BUS_DIR}/common.cpp)
target_include_directories(msk-bench-viewer PRIVATE ${MSK_BENCH_BUS_DIR})
target_link_libraries(msk-bench-viewer PRIVATE msk_viewer_node msk::atlas CLI11::CLI11 msk_warnings)
target_compile_definitions(msk-bench-viewer PRIVATE MSK_BENCH_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  MSK_BENCH_REPO_DIR="${PROJECT_SOURCE_DIR}")

if(BUILD_TESTING OR MSK_BUILD_TESTS)
  # Checks that the bench runs and prints valid JSON lines; no timing thresholds.
  add_test(NAME bench_viewer_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../bus/check_json_lines.py
                   $<TARGET_FILE:msk-bench-viewer> --quick)
  set_tests_properties(bench_viewer_quick PROPERTIES TIMEOUT 120 LABELS bench)
endif()
