# The recorder on the bus (Recorder, Player) and msk-bag.
find_package(spdlog REQUIRED)
add_library(msk_recorder_node recorder_node.cpp recorder_disk.cpp topic_readers.cpp player.cpp)
target_include_directories(msk_recorder_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msk_recorder_node PUBLIC msk::recorder msk::bus msk::runtime msk::timing Threads::Threads PRIVATE spdlog::spdlog msk_warnings)

find_package(CLI11 REQUIRED)
file(GLOB MSK_BAG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../cli/*.cpp)
add_executable(msk-bag ${MSK_BAG_SOURCES})
target_include_directories(msk-bag PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(msk-bag PRIVATE msk_recorder_node msk::cli msk::runtime msk_warnings)
msk_program(msk-bag)
