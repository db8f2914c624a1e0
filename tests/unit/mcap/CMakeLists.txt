# The MCAP library's tests: one binary (mcap_test) of every *_test.cpp here, the sample writer
# the external @mcap/core validation reads, and the generator of the seed corpus.
file(GLOB MSK_MCAP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(mcap_test ${MSK_MCAP_TESTS})
target_link_libraries(mcap_test PRIVATE msk::mcap GTest::gtest_main msk_warnings)
target_include_directories(mcap_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(mcap_test PRIVATE MSK_TEST_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
gtest_discover_tests(mcap_test PROPERTIES TIMEOUT 300 DISCOVERY_TIMEOUT 60)

add_executable(mcap_sample_writer sample_writer.cpp)
target_link_libraries(mcap_sample_writer PRIVATE msk::mcap msk_warnings)
add_executable(mcap_make_corpus make_corpus.cpp)
target_link_libraries(mcap_make_corpus PRIVATE msk::mcap msk_warnings)

# Files of our Writer read by the reference TypeScript reader (@mcap/core, indexed and
# streamed). Needs node; the script installs tests/tools/mcap-validate with `npm ci` when its
# node_modules is missing (the npm registry must then be reachable).
set(MSK_MCAP_VALIDATE_DIR ${PROJECT_SOURCE_DIR}/tests/tools/mcap-validate)
find_program(MSK_NODE node)
find_program(MSK_NPM npm)
if(MSK_NODE AND (EXISTS ${MSK_MCAP_VALIDATE_DIR}/node_modules/@mcap/core OR MSK_NPM))
  add_test(NAME mcap_validate_node
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_node.sh $<TARGET_FILE:mcap_sample_writer>
                   ${MSK_MCAP_VALIDATE_DIR} ${MSK_NODE})
  set_tests_properties(mcap_validate_node PROPERTIES TIMEOUT 300)
else()
  message(STATUS "mcap_validate_node: not registered (needs node, and npm or ${MSK_MCAP_VALIDATE_DIR}/node_modules)")
endif()
