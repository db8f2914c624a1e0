# The wrapping service: region poses -> wrapped lines of action (and, later, deformed muscle
# meshes). The algorithm library (msk::wrapping, no DDS).
file(GLOB MSK_WRAPPING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_wrapping ${MSK_WRAPPING_SOURCES})
add_library(msk::wrapping ALIAS msk_wrapping)
target_include_directories(msk_wrapping PUBLIC include PRIVATE src)
target_link_libraries(msk_wrapping PUBLIC msk::model PRIVATE msk_warnings)
# The per-frame loops of the deformation (guidance, volume, fold checks) gain from -O3's
# unrolling and vectorisation (the right-hand side's edge loop runs in half the time); the
# rest of the library, and the factor's solve in msk::geometry, are faster at -O2.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/deformation_guidance.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/deformation_volume.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/deformation_untangle.cpp
  PROPERTIES COMPILE_OPTIONS -O3)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
