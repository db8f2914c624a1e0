# msk-bench-fibres: fibre decomposition time on the LHDL muscles and the per-frame embedded
# and kinematic fibre updates over the LHDL hip_flexion.mot sweep. The sweep (lines of action
# per frame) is the wrapping benchmark's (bench/wrapping/sweep.*) and the JSON-line, stats and
# data-root helpers are the bus benchmark's (bench/bus), all compiled in here.
find_package(CLI11 REQUIRED)
set(MSK_BENCH_BUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../bus)
set(MSK_BENCH_WRAPPING_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../wrapping)
add_executable(msk-bench-fibres
  main.cpp
  decomposition_bench.cpp
  per_frame_bench.cpp
  ${MSK_BENCH_WRAPPING_DIR}/sweep.cpp
  ${MSK_BENCH_BUS_DIR}/json_line.cpp
  ${MSK_BENCH_BUS_DIR}/stats.cpp
  ${MSK_BENCH_BUS_DIR}/common.cpp)
target_include_directories(msk-bench-fibres PRIVATE ${MSK_BENCH_BUS_DIR} ${MSK_BENCH_WRAPPING_DIR})
target_link_libraries(msk-bench-fibres PRIVATE msk::fibres msk::wrapping msk::atlas msk::geometry msk::io msk::bus
                      msk::runtime CLI11::CLI11 msk_warnings)
target_compile_definitions(msk-bench-fibres PRIVATE MSK_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(BUILD_TESTING OR MSK_BUILD_TESTS)
  # Checks that the bench runs and prints valid JSON lines; no timing thresholds. It reads the
  # LHDL data, as the fibres' LHDL unit tests do.
  add_test(NAME bench_fibres_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../bus/check_json_lines.py
                   $<TARGET_FILE:msk-bench-fibres> --quick)
  set_tests_properties(bench_fibres_quick PROPERTIES TIMEOUT 300 LABELS bench)
  if(DEFINED MSK_DATA_ROOT)
    set_tests_properties(bench_fibres_quick PROPERTIES ENVIRONMENT "MSK_DATA_ROOT=${MSK_DATA_ROOT}")
  endif()
endif()
