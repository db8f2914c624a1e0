# msk-bench-fusion: per-frame registration, engine and retargeting time on real data and the
# phantom, and frames/s and latency of motion source -> fusion node -> region poses on the bus.
# The JSON-line builder, order statistics and endpoint helpers are the bus benchmark's
# (bench/bus/json_line.*, stats.*, common.*), compiled in here.
find_package(CLI11 REQUIRED)
set(MSK_BENCH_BUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../bus)
add_executable(msk-bench-fusion
  main.cpp
  cases.cpp
  compute.cpp
  inverse_kinematics.cpp
  node_role.cpp
  pipeline.cpp
  ${MSK_BENCH_BUS_DIR}/json_line.cpp
  ${MSK_BENCH_BUS_DIR}/stats.cpp
  ${MSK_BENCH_BUS_DIR}/common.cpp)
target_include_directories(msk-bench-fusion PRIVATE ${MSK_BENCH_BUS_DIR})
target_link_libraries(msk-bench-fusion PRIVATE msk_fusion_node msk::motion_source msk::fusion msk::scaling msk::atlas
                      msk::scaling_inputs msk::kinematics msk::process msk::bus CLI11::CLI11 msk_warnings)
target_compile_definitions(msk-bench-fusion PRIVATE MSK_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(BUILD_TESTING OR MSK_BUILD_TESTS)
  # Checks that the bench runs and prints valid JSON lines; no timing thresholds.
  add_test(NAME bench_fusion_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../bus/check_json_lines.py
                   $<TARGET_FILE:msk-bench-fusion> --quick)
  set_tests_properties(bench_fusion_quick PROPERTIES TIMEOUT 120 LABELS bench)
endif()
