# The motion source: streams a marker trial (TRC, C3D, the phantom's walk, or an OpenSim .mot
# played through a model's joints) onto motion/marker_set and motion/markers. The library
# (msk_motion_source: inputs, schedule, frames, the bus writer) and the thin main.
file(GLOB MSK_MOTION_SOURCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_motion_source ${MSK_MOTION_SOURCE_SOURCES})
add_library(msk::motion_source ALIAS msk_motion_source)
target_include_directories(msk_motion_source PUBLIC include PRIVATE src)
target_link_libraries(msk_motion_source PUBLIC msk::bus msk::model msk::io msk::runtime PRIVATE msk::atlas msk::kinematics msk_warnings)

find_package(CLI11 REQUIRED)
add_executable(msk-motion-source main.cpp)
target_link_libraries(msk-motion-source PRIVATE msk_motion_source msk::cli msk::runtime msk_warnings)
msk_program(msk-motion-source)
