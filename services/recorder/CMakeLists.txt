# The recorder: any topics to MCAP files and back onto a domain. The library (msk::recorder)
# holds the recording model (streams, topic selection, split files, snapshot window, reading
# recordings back); node/ puts it on the bus; main.cpp is msk-bag.
file(GLOB MSK_RECORDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_recorder ${MSK_RECORDER_SOURCES})
add_library(msk::recorder ALIAS msk_recorder)
target_include_directories(msk_recorder PUBLIC include PRIVATE src)
target_link_libraries(msk_recorder PUBLIC msk::mcap msk::bus PRIVATE msk_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
