# msk-bench-mesh-io: VTP write (raw and zlib) and read throughput on a synthetic 260K-vertex
# mesh, and the load time of the LHDL meshes when the data are present.
# The JSON-line builder is the bus benchmark's (bench/bus/json_line.*), compiled in here.
add_executable(msk-bench-mesh-io main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../bus/json_line.cpp)
target_include_directories(msk-bench-mesh-io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../bus)
target_link_libraries(msk-bench-mesh-io PRIVATE msk::io msk_warnings)
set(MSK_BENCH_DATA_ROOT "${PROJECT_SOURCE_DIR}/../shared/data")
target_compile_definitions(msk-bench-mesh-io PRIVATE MSK_BENCH_DATA_ROOT="${MSK_BENCH_DATA_ROOT}")

if(BUILD_TESTING OR MSK_BUILD_TESTS)
  # Checks that the bench runs and prints valid JSON lines; no timing thresholds.
  add_test(NAME bench_mesh_io_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../bus/check_json_lines.py
                   $<TARGET_FILE:msk-bench-mesh-io> --quick)
  set_tests_properties(bench_mesh_io_quick PROPERTIES TIMEOUT 120 LABELS bench)
endif()
