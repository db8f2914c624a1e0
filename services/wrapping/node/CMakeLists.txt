# The wrapping node (the library on the bus, one worker thread per muscle) and the thin main.
add_library(msk_wrapping_node wrapping_node.cpp muscle_worker.cpp series_writer.cpp)
target_include_directories(msk_wrapping_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msk_wrapping_node PUBLIC msk::wrapping msk::bus msk::model_bus msk::runtime msk::io Threads::Threads PRIVATE msk_warnings)

find_package(CLI11 REQUIRED)
add_executable(msk-wrapping ../main.cpp)
target_link_libraries(msk-wrapping PRIVATE msk_wrapping_node msk::io msk::cli msk::runtime msk_warnings)
msk_program(msk-wrapping)
