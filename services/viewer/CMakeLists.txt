# The viewer bridge: the pipeline's topics to browsers. The library (msk::viewer, no
# participant and no sockets) holds the scene and the binary message format; it takes the
# bus's sample info and topic names, so it links msk::bus; node/ has the bus side and the
# HTTP + WebSocket server (Boost.Beast); web/ the page (three.js from npm at build time).
find_package(nlohmann_json 3 REQUIRED)
add_library(msk_viewer src/message.cpp src/scene.cpp src/scene_apply.cpp src/model_message.cpp
  src/problem_log.cpp src/foxglove_protocol.cpp)
add_library(msk::viewer ALIAS msk_viewer)
target_include_directories(msk_viewer PUBLIC include PRIVATE src)
target_link_libraries(msk_viewer PUBLIC msk::model msk::bus msk::timing nlohmann_json::nlohmann_json PRIVATE msk_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/web/web.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/web/web.cmake)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
