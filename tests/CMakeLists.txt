# Integration tests: in-process participants (and a child process for cross-process
# runs), every test against every vendor pair. Each test binary gets its own DDS
# domain and every test its own partition.
include(GoogleTest)

add_subdirectory(harness)

add_executable(msk-wire-echo tools/wire_echo.cpp)
target_link_libraries(msk-wire-echo PRIVATE msk::bus msk_warnings)

set(MSK_TEST_DOMAIN_NEXT 110)
function(msk_integration_test name)
  add_executable(${name} integration/${name}.cpp)
  target_link_libraries(${name} PRIVATE msk_test_harness GTest::gtest_main msk_warnings ${ARGN})
  target_compile_definitions(${name} PRIVATE MSK_WIRE_ECHO="$<TARGET_FILE:msk-wire-echo>")
  add_dependencies(${name} msk-wire-echo)
  # The cases of one binary share its domain (each in a partition of its own, but discovery
  # spans the domain): they never run at the same time under ctest -j; other binaries may.
  gtest_discover_tests(${name}
    PROPERTIES ENVIRONMENT "MSK_TEST_DOMAIN=${MSK_TEST_DOMAIN_NEXT}" TIMEOUT 300
               RESOURCE_LOCK "dds_domain_${MSK_TEST_DOMAIN_NEXT}"
    DISCOVERY_TIMEOUT 60)
  math(EXPR next "${MSK_TEST_DOMAIN_NEXT} + 1")
  set(MSK_TEST_DOMAIN_NEXT ${next} PARENT_SCOPE)
endfunction()

msk_integration_test(typed_roundtrip_test)
msk_integration_test(large_sample_test)
msk_integration_test(untyped_test)
msk_integration_test(errors_test)
msk_integration_test(api_test)
msk_integration_test(cross_process_test)
msk_integration_test(model_bus_test msk::model_bus)
msk_integration_test(scaling_node_test msk_scaling_node msk::model)
msk_integration_test(fusion_node_test msk_fusion_node msk::model)
msk_integration_test(wrapping_node_test msk_wrapping_node msk::model msk::atlas)
msk_integration_test(motion_source_test msk_motion_source)
msk_integration_test(marker_perturbation_test msk_motion_source)
msk_integration_test(fibres_node_test msk_fibres_node msk::model)
msk_integration_test(recorder_test msk_recorder_node)
target_include_directories(recorder_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
msk_integration_test(recorder_features_test msk_recorder_node)
target_include_directories(recorder_features_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
msk_integration_test(viewer_bridge_test msk_viewer_node msk::model)
msk_integration_test(runtime_status_test msk::runtime)
msk_integration_test(reader_matches_test msk::runtime)
msk_integration_test(security_test msk::deploy_security msk::process)
msk_integration_test(bus_ownership_test msk::deploy_security)
add_executable(msk-secure-peer tools/secure_peer.cpp)
target_link_libraries(msk-secure-peer PRIVATE msk::bus msk_warnings)
target_compile_definitions(security_test PRIVATE MSK_SECURE_PEER="$<TARGET_FILE:msk-secure-peer>")
add_dependencies(security_test msk-secure-peer)

set(MSK_DATA_ROOT "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Root of the real datasets")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/netns/CMakeLists.txt)
  add_subdirectory(netns)
endif()

# Command-line tools end to end, on the real data beside the checkout.
add_test(NAME msk_model_convert
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_model_convert.sh $<TARGET_FILE:msk-model>
                 ${PROJECT_SOURCE_DIR} ${MSK_DATA_ROOT})
set_tests_properties(msk_model_convert PROPERTIES TIMEOUT 300)
add_test(NAME msk_scaling_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_scaling_cli.sh $<TARGET_FILE:msk-scaling>
                 $<TARGET_FILE:msk-model> ${PROJECT_SOURCE_DIR})
set_tests_properties(msk_scaling_cli PROPERTIES TIMEOUT 300)
# The fusion pipeline as processes (model publisher, motion source, msk-fusion) across vendors,
# on a domain of its own outside the integration tests' (MSK_TEST_DOMAIN_NEXT, 110 up).
add_test(NAME msk_fusion_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_fusion_cli.sh $<TARGET_FILE:msk-fusion>
                 $<TARGET_FILE:msk-motion-source> $<TARGET_FILE:msk-model> ${PROJECT_SOURCE_DIR} ${MSK_DATA_ROOT} 150)
set_tests_properties(msk_fusion_cli PROPERTIES TIMEOUT 300)
# The fibres' joint sweep tool on the LHDL hip (CSV, SVG, seed 001 comparison, .osim).
add_test(NAME msk_fibres_sweep_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_fibres_sweep_cli.sh $<TARGET_FILE:msk-fibres-sweep>
                 ${PROJECT_SOURCE_DIR} ${MSK_DATA_ROOT})
set_tests_properties(msk_fibres_sweep_cli PROPERTIES TIMEOUT 300)

# msk-bag as processes: SIGKILL and recover, control, a full disk, play and filter; then the
# whole pipeline at 200 Hz recorded without loss. Domains of their own (outside 110 up).
find_program(MSK_NODE node)
set(MSK_MCAP_VALIDATE "")
if(MSK_NODE)
  set(MSK_MCAP_VALIDATE ${PROJECT_SOURCE_DIR}/tests/tools/mcap-validate/validate.mjs)
endif()
add_test(NAME msk_bag_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_bag_cli.sh $<TARGET_FILE:msk-bag>
                 $<TARGET_FILE:msk-motion-source> ${PROJECT_SOURCE_DIR} 151 "${MSK_MCAP_VALIDATE}")
set_tests_properties(msk_bag_cli PROPERTIES TIMEOUT 300)
# The phantom pipeline recorded with each vendor's writers, every message decoded by Foxglove's
# own OMG IDL libraries and compared with what was published, and the Foxglove scene of it and
# of a real-data recording checked per frame; domains 172 and 173.
add_test(NAME foxglove_decode
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/foxglove_decode.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 172
                 ${MSK_DATA_ROOT})
set_tests_properties(foxglove_decode PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
# msk-fusion with inverse kinematics on gait2392 subject01 (OpenSim's setup file), across
# vendors, its .mot and marker errors as OpenSim writes them; domain 176.
add_test(NAME fusion_ik
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/fusion_ik.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 176
                 ${MSK_DATA_ROOT})
set_tests_properties(fusion_ik PROPERTIES TIMEOUT 200)
# The phantom pipeline as processes in the lossless stream mode, its 240 frames as fast as the
# slowest stage takes them: every muscle's line set, surface and fibre set of every frame
# recorded; domain 177.
# msk-analyze end to end: the phantom twice (byte-identical tables) and gait2392; domains 178-180.
add_test(NAME msk_analyze
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_analyze.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 178)
set_tests_properties(msk_analyze PROPERTIES TIMEOUT 900 ENVIRONMENT "MSK_DATA_ROOT=${MSK_DATA_ROOT}")
add_test(NAME lossless_pipeline
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/lossless_pipeline.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 177)
set_tests_properties(lossless_pipeline PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
# The viewer serving Foxglove's WebSocket protocol to Foxglove's own client, both vendors;
# domains 174 and 175, ports 18474 and 18475.
add_test(NAME foxglove_live
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/foxglove_live.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 174 18474)
set_tests_properties(foxglove_live PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
add_test(NAME msk_bag_pipeline_zero_loss
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_bag_pipeline.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 152 25)
set_tests_properties(msk_bag_pipeline_zero_loss PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
# msk-launch: the phantom pipeline from a deployment file, a service killed and restarted, the
# stop order, a failing service; domains 160 and 161.
add_test(NAME msk_launch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_launch.sh ${PROJECT_BINARY_DIR}
                                 ${PROJECT_SOURCE_DIR} 160)
set_tests_properties(msk_launch PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
# A stage restarted by the launcher alone: the frames it missed, in the recording and on its
# status; domain 164.
add_test(NAME msk_launch_restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_launch_restart.sh
                                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 164)
set_tests_properties(msk_launch_restart PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME msk_launch_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_launch_check.sh $<TARGET_FILE:msk-launch>
                                       ${PROJECT_SOURCE_DIR})
set_tests_properties(msk_launch_check PROPERTIES TIMEOUT 120 ENVIRONMENT "MSK_DATA_ROOT=${MSK_DATA_ROOT}")
# The muscle view in headless Chromium (playwright-core from the page's npm lock), on the live
# phantom pipeline and on a replay; domains 153 and 154.
if(TARGET msk_viewer_web)
  add_test(NAME msk_viewer_browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/msk_viewer_browser.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 153)
  set_tests_properties(msk_viewer_browser PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
  # The page alone: its protocol reader (node --test), and the page in Chromium against a
  # scripted bridge (pause/resume, a new revision, reconnecting) served from the built web root.
  find_program(MSK_NODE node REQUIRED)
  set(web ${PROJECT_SOURCE_DIR}/services/viewer/web)
  file(GLOB page_tests CONFIGURE_DEPENDS ${web}/test/*.test.mjs)
  add_test(NAME viewer_page_protocol COMMAND ${MSK_NODE} --test ${page_tests})
  add_test(NAME viewer_page_mock_bridge
           COMMAND ${MSK_NODE} ${web}/test/viewer_e2e.mjs --mock --www ${PROJECT_BINARY_DIR}/services/viewer/www)
  set_tests_properties(viewer_page_protocol viewer_page_mock_bridge PROPERTIES TIMEOUT 300)
endif()
msk_integration_test(ownership_test)
msk_integration_test(back_pressure_test msk::model_bus)
target_compile_definitions(back_pressure_test PRIVATE MSK_FIBRES="$<TARGET_FILE:msk-fibres>")
add_dependencies(back_pressure_test msk-fibres)
msk_integration_test(failover_test msk_motion_source msk::model_bus)
target_compile_definitions(failover_test PRIVATE MSK_FUSION="$<TARGET_FILE:msk-fusion>"
                                                 MSK_WRAPPING="$<TARGET_FILE:msk-wrapping>")
add_dependencies(failover_test msk-fusion msk-wrapping)
# The phantom pipeline with DDS Security from a deployment's security section, vendors
# alternating; a secured player and recorder; domain 184, port 18484.
add_test(NAME secure_pipeline COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/secure_pipeline.sh ${PROJECT_BINARY_DIR}
                                      ${PROJECT_SOURCE_DIR} 184 18484)
set_tests_properties(secure_pipeline PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
# The wire of a secured run, captured with tcpdump on the loopback, next to a plain one;
# domain 185.
add_test(NAME secure_wire COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/secure_wire.sh ${PROJECT_BINARY_DIR}
                                  ${PROJECT_SOURCE_DIR} 185)
set_tests_properties(secure_wire PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
