# The scaling service: atlas + patient landmarks -> patient model. The algorithm library
# (msk::scaling, no DDS), the bus node and the thin main.
find_package(nlohmann_json 3 REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)

file(GLOB MSK_SCALING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_scaling ${MSK_SCALING_SOURCES})
add_library(msk::scaling ALIAS msk_scaling)
target_include_directories(msk_scaling PUBLIC include PRIVATE src ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(msk_scaling PUBLIC msk::model msk::io msk::geometry
                      PRIVATE nlohmann_json::nlohmann_json ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} msk_warnings)

# The node: the library on the bus.
add_library(msk_scaling_node node/scaling_node.cpp)
target_include_directories(msk_scaling_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(msk_scaling_node PUBLIC msk::scaling msk::bus msk::model PRIVATE msk_warnings)

find_package(CLI11 REQUIRED)
add_executable(msk-scaling main.cpp cli_inputs.cpp)
target_link_libraries(msk-scaling PRIVATE msk_scaling_node msk::atlas msk::io CLI11::CLI11 msk_warnings)
