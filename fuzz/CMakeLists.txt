# libFuzzer targets, one per parser: fuzz/fuzz_<parser>.cpp defines LLVMFuzzerTestOneInput.
# Built only with clang and -DMSK_FUZZ=ON (scripts/fuzz does both and runs each target).
file(GLOB MSK_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${MSK_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE msk::io)
  if(name MATCHES "^fuzz_(landmarks_csv|marker_mapping|slicer_markups)$")
    target_link_libraries(${name} PRIVATE msk::scaling_inputs)
  endif()
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
