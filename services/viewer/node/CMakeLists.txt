# The bridge on the bus and its HTTP + WebSocket server (Boost.Beast, header-only; its heavy
# headers stay in viewer_server.cpp and websocket_session.cpp), and the thin main.
find_package(Boost 1.74 REQUIRED)
add_library(msk_viewer_node viewer_bridge.cpp viewer_server.cpp websocket_session.cpp static_files.cpp
  viewer_client.cpp foxglove_channels.cpp foxglove_session.cpp)
target_include_directories(msk_viewer_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msk_viewer_node PUBLIC msk::viewer msk::bus msk::model_bus msk::runtime msk::recorder msk::wire_cdr
  Boost::headers Threads::Threads PRIVATE msk_warnings)

find_package(CLI11 REQUIRED)
add_executable(msk-viewer ../main.cpp)
target_link_libraries(msk-viewer PRIVATE msk_viewer_node msk::cli msk::runtime msk::process msk_warnings)
if(DEFINED MSK_VIEWER_WEB_ROOT)
  target_compile_definitions(msk-viewer PRIVATE MSK_VIEWER_DEFAULT_WEB_ROOT="${MSK_VIEWER_WEB_ROOT}")
endif()
if(TARGET msk_viewer_web)
  add_dependencies(msk-viewer msk_viewer_web)
endif()
msk_program(msk-viewer)
# The page beside the program: PREFIX/share/msk/viewer/www (main.cpp looks there first).
if(DEFINED MSK_VIEWER_WEB_ROOT)
  install(DIRECTORY ${MSK_VIEWER_WEB_ROOT}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/msk/viewer/www)
endif()
