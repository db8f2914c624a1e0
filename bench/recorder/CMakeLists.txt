# msk-bench-recorder: the disk's sequential write bandwidth, recording throughput through the
# BagWriter and through the bus (Recorder), and the Player's replay timing. The JSON-line,
# stats and endpoint helpers are the bus benchmark's (bench/bus), compiled in here.
find_package(CLI11 REQUIRED)
set(MSK_BENCH_BUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../bus)
add_executable(msk-bench-recorder
  main.cpp
  disk.cpp
  payloads.cpp
  record_bench.cpp
  record_bus.cpp
  replay_bench.cpp
  ${MSK_BENCH_BUS_DIR}/json_line.cpp
  ${MSK_BENCH_BUS_DIR}/stats.cpp
  ${MSK_BENCH_BUS_DIR}/common.cpp)
target_include_directories(msk-bench-recorder PRIVATE ${MSK_BENCH_BUS_DIR})
target_link_libraries(msk-bench-recorder PRIVATE msk_recorder_node msk::recorder msk::mcap msk::bus CLI11::CLI11
                      msk_warnings)
target_compile_definitions(msk-bench-recorder PRIVATE MSK_BENCH_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")

if(BUILD_TESTING OR MSK_BUILD_TESTS)
  # Checks that the bench runs and prints valid JSON lines; no timing thresholds.
  add_test(NAME bench_recorder_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../bus/check_json_lines.py
                   $<TARGET_FILE:msk-bench-recorder> --quick)
  set_tests_properties(bench_recorder_quick PROPERTIES TIMEOUT 120 LABELS bench)
endif()
