# The integration tests' harness: in-process participants on an isolated domain and partition.
add_library(msk_test_harness STATIC src/bus_fixture.cpp)
target_include_directories(msk_test_harness PUBLIC include)
target_link_libraries(msk_test_harness PUBLIC msk::bus msk::process GTest::gtest PRIVATE msk_warnings)
target_compile_definitions(msk_test_harness PRIVATE MSK_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
