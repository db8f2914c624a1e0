# The fibres service: muscle surfaces with their attachment areas -> fibres (seed 001, seed
# 003, seed 000 §5). The algorithm library (msk::fibres, no DDS).
file(GLOB MSK_FIBRES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_fibres ${MSK_FIBRES_SOURCES})
add_library(msk::fibres ALIAS msk_fibres)
target_include_directories(msk_fibres PUBLIC include PRIVATE src)
# The exports (VTP polylines, .osim path actuators) use the file formats and tinyxml2.
find_package(tinyxml2 REQUIRED)
# The mean value weights' loops vectorise only with GCC's dynamic cost model (-O2's default
# model leaves loops that need an epilogue scalar), sqrt without errno, and both branches of the
# half-angle tangent evaluated (no trapping assumed). None of these changes a value: the same
# IEEE operations run, two at a time.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/mean_value.cpp PROPERTIES COMPILE_OPTIONS
    "-fvect-cost-model=dynamic;-fno-math-errno;-fno-trapping-math")
endif()
target_link_libraries(msk_fibres PUBLIC msk::model msk::geometry msk::io PRIVATE tinyxml2::tinyxml2 msk_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
add_subdirectory(sweep)
