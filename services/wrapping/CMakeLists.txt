# The wrapping service: region poses -> wrapped lines of action (and, later, deformed muscle
# meshes). The algorithm library (msk::wrapping, no DDS).
file(GLOB MSK_WRAPPING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_wrapping ${MSK_WRAPPING_SOURCES})
add_library(msk::wrapping ALIAS msk_wrapping)
target_include_directories(msk_wrapping PUBLIC include PRIVATE src)
target_link_libraries(msk_wrapping PUBLIC msk::model PRIVATE msk_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
