# msk-bench-scaling: each scaling method on the LHDL atlas (or the phantom with --quick).
add_executable(msk-bench-scaling main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../bus/json_line.cpp)
target_include_directories(msk-bench-scaling PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../bus)
target_link_libraries(msk-bench-scaling PRIVATE msk::scaling msk::atlas msk_warnings)
target_compile_definitions(msk-bench-scaling PRIVATE MSK_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(BUILD_TESTING OR MSK_BUILD_TESTS)
  add_test(NAME bench_scaling_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../bus/check_json_lines.py
                   $<TARGET_FILE:msk-bench-scaling> --quick)
  set_tests_properties(bench_scaling_quick PROPERTIES TIMEOUT 120 LABELS bench)
endif()
