# The scaling service: atlas + patient landmarks -> patient model. The algorithm library
# (msk::scaling, no DDS), the bus node and the thin main.
find_package(nlohmann_json 3 REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)

# Patient landmark inputs (CSV, Slicer markups, static trials, derived points): a library of
# their own on msk::io only, so the fuzz build of their parsers stays small.
set(MSK_SCALING_INPUT_NAMES csv_table landmarks_csv json_locate slicer_markups static_trial sphere_fit hip_regression)
list(TRANSFORM MSK_SCALING_INPUT_NAMES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/src/ OUTPUT_VARIABLE MSK_SCALING_INPUT_SOURCES)
list(TRANSFORM MSK_SCALING_INPUT_SOURCES APPEND .cpp)
add_library(msk_scaling_inputs ${MSK_SCALING_INPUT_SOURCES})
add_library(msk::scaling_inputs ALIAS msk_scaling_inputs)
target_include_directories(msk_scaling_inputs PUBLIC include PRIVATE src)
target_link_libraries(msk_scaling_inputs PUBLIC msk::io PRIVATE nlohmann_json::nlohmann_json msk_warnings)

file(GLOB MSK_SCALING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM MSK_SCALING_SOURCES ${MSK_SCALING_INPUT_SOURCES})
add_library(msk_scaling ${MSK_SCALING_SOURCES})
add_library(msk::scaling ALIAS msk_scaling)
target_include_directories(msk_scaling PUBLIC include PRIVATE src ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(msk_scaling PUBLIC msk::scaling_inputs msk::model msk::io msk::geometry
                      PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} msk_warnings)

# The node: the library on the bus.
add_library(msk_scaling_node node/scaling_node.cpp)
target_include_directories(msk_scaling_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node/include)
target_link_libraries(msk_scaling_node PUBLIC msk::scaling msk::bus msk::model_bus msk::runtime PRIVATE msk_warnings)

find_package(CLI11 REQUIRED)
add_executable(msk-scaling main.cpp cli_inputs.cpp)
target_link_libraries(msk-scaling PRIVATE msk_scaling_node msk::atlas msk::io msk::cli msk::runtime msk_warnings)
msk_program(msk-scaling)
