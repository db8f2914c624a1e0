# msk-bench-wrapping: per-frame muscle deformation (with CGAL's ARAP as the peer) and the
# wrapping service's sustained rate on the bus. arap_peer.cpp is the one CGAL-heavy unit.
find_package(CLI11 REQUIRED)
# arap_peer.cpp uses CGAL directly; Surface_mesh_deformation's default solver needs
# CGAL_EIGEN3_ENABLED, which CGAL::Eigen3_support defines (it needs EIGEN3_FOUND in scope).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
include(${CGAL_MODULES_DIR}/CGAL_Eigen3_support.cmake)
set(MSK_BENCH_BUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../bus)
add_executable(msk-bench-wrapping
  main.cpp
  sweep.cpp
  compute.cpp
  arap_peer.cpp
  service.cpp
  ${MSK_BENCH_BUS_DIR}/json_line.cpp
  ${MSK_BENCH_BUS_DIR}/stats.cpp
  ${MSK_BENCH_BUS_DIR}/common.cpp)
target_include_directories(msk-bench-wrapping PRIVATE ${MSK_BENCH_BUS_DIR})
target_link_libraries(msk-bench-wrapping PRIVATE msk_wrapping_node msk::wrapping msk::atlas msk::geometry msk::io
                      msk::bus CLI11::CLI11 CGAL::CGAL CGAL::Eigen3_support msk_warnings)
target_compile_definitions(msk-bench-wrapping PRIVATE MSK_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(BUILD_TESTING OR MSK_BUILD_TESTS)
  # Checks that the bench runs and prints valid JSON lines; no timing thresholds.
  add_test(NAME bench_wrapping_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../bus/check_json_lines.py
                   $<TARGET_FILE:msk-bench-wrapping> --quick)
  set_tests_properties(bench_wrapping_quick PROPERTIES TIMEOUT 300 LABELS bench)
endif()
