# msk-bench-bus: round-trip latency and throughput of the bus across vendors, with
# Cyclone's ddsperf as the raw reference measured in the same run.
find_package(CLI11 REQUIRED)
add_executable(msk-bench-bus
  main.cpp
  common.cpp
  ddsperf.cpp
  json_line.cpp
  payload.cpp
  rtt.cpp
  stats.cpp
  suite.cpp
  throughput.cpp)
target_link_libraries(msk-bench-bus PRIVATE msk::bus msk::process msk::deploy_security CLI11::CLI11 msk_warnings)
target_compile_definitions(msk-bench-bus PRIVATE MSK_BENCH_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")

if(BUILD_TESTING OR MSK_BUILD_TESTS)
  # Checks that the bench runs and prints valid JSON lines; no timing thresholds.
  add_test(NAME bench_bus_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_json_lines.py
                   $<TARGET_FILE:msk-bench-bus> --quick --secure)
  set_tests_properties(bench_bus_quick PROPERTIES TIMEOUT 120 LABELS bench)
  # Two rounds of ddsperf and our round trips, with the ratio's spread (Cyclone's pair only).
  add_test(NAME bench_bus_rounds
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_json_lines.py
                   $<TARGET_FILE:msk-bench-bus> --quick --rounds 2 --vendors cyclonedds --no-throughput)
  set_tests_properties(bench_bus_rounds PROPERTIES TIMEOUT 120 LABELS bench)
endif()
