# msk-launch: the supervisor's decisions (library msk_launch, no bus, no processes), the bus
# side (status monitor, status/launch writer) and the thin main with its verbs.
add_library(msk_launch src/supervisor.cpp src/table.cpp)
add_library(msk::launch ALIAS msk_launch)
target_include_directories(msk_launch PUBLIC include)
target_link_libraries(msk_launch PUBLIC msk::deploy msk::timing PRIVATE msk_warnings)

add_library(msk_launch_node node/status_monitor.cpp)
target_include_directories(msk_launch_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(msk_launch_node PUBLIC msk::launch msk::bus msk::runtime PRIVATE msk_warnings)

add_executable(msk-launch main.cpp run.cpp launcher.cpp observe.cpp files.cpp)
target_link_libraries(msk-launch PRIVATE msk_launch_node msk::deploy msk::process msk::cli msk::runtime msk_warnings)
target_compile_definitions(msk-launch PRIVATE MSK_BUILD_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
msk_program(msk-launch)
