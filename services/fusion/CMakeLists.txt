# The fusion service: motion frames -> region poses and joint centres (registration,
# calibration of technical clusters, functional joint centres, Kalman retargeting). The
# algorithm library (msk::fusion, no DDS), the bus node, the thin main, and the motion
# source that streams trials onto the bus.
file(GLOB MSK_FUSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_fusion ${MSK_FUSION_SOURCES})
add_library(msk::fusion ALIAS msk_fusion)
target_include_directories(msk_fusion PUBLIC include PRIVATE src)
target_link_libraries(msk_fusion PUBLIC msk::model msk::io msk::kinematics msk::scaling_inputs PRIVATE msk_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/source/CMakeLists.txt)
  add_subdirectory(source)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
