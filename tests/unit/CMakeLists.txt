# Unit tests of the libraries: every tests/unit/<lib>/<name>_test.cpp is one test binary
# linking msk::<lib>. Tests that read ../shared/data get MSK_DATA_ROOT in their environment.
include(GoogleTest)
set(MSK_DATA_ROOT "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Root of the real datasets")
foreach(lib geometry io security model atlas cli deploy launch process runtime scaling fusion wrapping fibres kinematics analysis)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/*_test.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${lib}_${name} ${src})
    target_link_libraries(${lib}_${name} PRIVATE msk::${lib} GTest::gtest_main msk_warnings)
    target_include_directories(${lib}_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${lib}_${name} PRIVATE MSK_TEST_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/${lib}/corpus"
      MSK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${lib}_${name}
      PROPERTIES ENVIRONMENT "MSK_DATA_ROOT=${MSK_DATA_ROOT}" TIMEOUT 300
      DISCOVERY_TIMEOUT 60)
  endforeach()
endforeach()
# Plain CDR (libs/cdr) of the wire types through the generated wire code: cdr_cdr_test.
add_executable(cdr_cdr_test ${CMAKE_CURRENT_SOURCE_DIR}/cdr/cdr_test.cpp)
target_link_libraries(cdr_cdr_test PRIVATE msk::wire_cdr GTest::gtest_main msk_warnings)
gtest_discover_tests(cdr_cdr_test PROPERTIES TIMEOUT 300 DISCOVERY_TIMEOUT 60)
# The MCAP library's tests are one binary, mcap_test, with helpers beside it (see mcap/).
add_subdirectory(mcap)
# The recorder library's tests: one binary of every *_test.cpp in recorder/ (no DDS
# participants: streams, topic selection, split files, reading back, snapshot window). The
# target is recorder_unit_test because tests/ has the on-bus recorder_test.
file(GLOB MSK_RECORDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/recorder/*_test.cpp)
add_executable(recorder_unit_test ${MSK_RECORDER_TESTS})
target_link_libraries(recorder_unit_test PRIVATE msk::recorder GTest::gtest_main msk_warnings)
target_include_directories(recorder_unit_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The scene test encodes wire samples (msk::wire_cdr) and decodes the recorder's scene
# messages with the scene types generated in the recorder's build directory (scene/cdr.hpp).
target_link_libraries(recorder_unit_test PRIVATE msk::wire_cdr)
target_include_directories(recorder_unit_test PRIVATE $<TARGET_PROPERTY:msk_recorder,BINARY_DIR>/generated)
gtest_discover_tests(recorder_unit_test PROPERTIES TIMEOUT 300 DISCOVERY_TIMEOUT 60)
# The viewer bridge library's tests: one binary of every *_test.cpp in viewer/ (messages, the
# scene on the phantom model, the problem log, the page's static files; no DDS and no
# sockets). msk_viewer_node brings msk::viewer and read_static_file (node/server_state.hpp).
file(GLOB MSK_VIEWER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/*_test.cpp)
add_executable(viewer_unit_test ${MSK_VIEWER_TESTS})
target_link_libraries(viewer_unit_test PRIVATE msk_viewer_node GTest::gtest_main msk_warnings)
target_include_directories(viewer_unit_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(viewer_unit_test PROPERTIES TIMEOUT 300 DISCOVERY_TIMEOUT 60)
# The kinematics tests check the bodies' frames against the atlas's forward kinematics.
target_link_libraries(kinematics_kinematics_test PRIVATE msk::atlas)
# The PKI test looks into the keys and certificates with OpenSSL itself.
find_package(OpenSSL REQUIRED)
target_link_libraries(security_pki_test PRIVATE OpenSSL::Crypto)
# The material test makes a deployment's security material (tools/msk_security's library).
target_link_libraries(security_material_test PRIVATE msk::deploy_security)
# The LHDL scaling test starts from the atlas manifest.
target_link_libraries(scaling_scaling_lhdl_test PRIVATE msk::atlas)
# The real-data fusion test builds its models from the atlas manifest, an .osim and scaling.
target_link_libraries(fusion_fusion_real_data_test PRIVATE msk::atlas msk::scaling)
# The inverse kinematics fusion test makes its patient model from the .osim.
target_link_libraries(fusion_fusion_inverse_kinematics_test PRIVATE msk::atlas msk::scaling msk::wrapping)
# The LHDL lines-of-action test starts from the atlas manifest.
target_link_libraries(wrapping_lines_lhdl_test PRIVATE msk::atlas)
# The LHDL deformation test starts from the atlas manifest.
target_link_libraries(wrapping_deformation_test PRIVATE msk::atlas)
# The line evaluator is private to the deformation: its test reads the library's own headers.
target_include_directories(wrapping_line_evaluator_test PRIVATE ${PROJECT_SOURCE_DIR}/services/wrapping/src)
# The LHDL harmonic-field test starts from the atlas manifest.
target_link_libraries(fibres_field_lhdl_test PRIVATE msk::atlas)
target_link_libraries(fibres_decomposition_lhdl_test PRIVATE msk::atlas)
# The per-surface precomputations are checked on the LHDL muscles too.
target_link_libraries(fibres_basis_lhdl_test PRIVATE msk::atlas)
# The fibre export tests read the written .osim back with tinyxml2, the .osim reader and the
# atlas's OpenSim kinematics; the LHDL one starts from the atlas manifest.
find_package(tinyxml2 REQUIRED)
target_link_libraries(fibres_export_test PRIVATE msk::atlas tinyxml2::tinyxml2)
target_link_libraries(fibres_export_lhdl_test PRIVATE msk::atlas tinyxml2::tinyxml2)
# The LHDL joint sweeps read the .mot sweeps and start from the atlas manifest.
target_link_libraries(fibres_joint_sweep_lhdl_test PRIVATE msk::atlas msk::io)
# The LHDL embedded-mode test deforms the muscles with the wrapping service's deformer.
target_link_libraries(fibres_embedded_lhdl_test PRIVATE msk::atlas msk::io msk::wrapping)
# The algorithm libraries link no DDS: their unit test binaries, and the fibres' sweep tool,
# are checked with ldd against a control that links the bus (tests/tools/no_dds_in_link.sh).
set(MSK_NO_DDS_BINARIES $<TARGET_FILE:msk-fibres-sweep>)
foreach(lib geometry io security model atlas scaling fusion wrapping fibres kinematics deploy process)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/*_test.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    list(APPEND MSK_NO_DDS_BINARIES $<TARGET_FILE:${lib}_${name}>)
  endforeach()
endforeach()
add_test(NAME layers_algorithm_tests_link_no_dds
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/no_dds_in_link.sh $<TARGET_FILE:model_bus_test>
                 ${MSK_NO_DDS_BINARIES})
