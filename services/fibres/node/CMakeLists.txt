# The fibres node (the library on the bus, one worker thread per muscle) and the thin main.
add_library(msk_fibres_node basis_cache.cpp fibres_node.cpp fibre_worker.cpp muscle_decomposition.cpp fibres_options.cpp fibres_wire.cpp
  fibre_series_writer.cpp)
target_include_directories(msk_fibres_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msk_fibres_node PUBLIC msk::fibres msk::wrapping msk::bus msk::model_bus msk::runtime Threads::Threads PRIVATE msk_warnings)

find_package(CLI11 REQUIRED)
add_executable(msk-fibres ../main.cpp)
target_link_libraries(msk-fibres PRIVATE msk_fibres_node msk::cli msk::runtime msk_warnings)
msk_program(msk-fibres)
