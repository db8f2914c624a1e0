# Leak tests, built only in the sanitizer build of scripts/fuzz (AddressSanitizer with its leak
# checker): integration tests whose paths create and release vendor handles, failures half-way
# included. scripts/fuzz runs each; LeakSanitizer fails it at exit when anything leaked.
find_package(GTest REQUIRED)
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/harness ${CMAKE_CURRENT_BINARY_DIR}/harness)
add_executable(leak_bus_ownership_test ${PROJECT_SOURCE_DIR}/tests/integration/bus_ownership_test.cpp)
target_link_libraries(leak_bus_ownership_test PRIVATE msk_test_harness msk::deploy_security GTest::gtest_main)
