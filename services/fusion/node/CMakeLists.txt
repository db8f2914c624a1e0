# The fusion node (the library on the bus) and the thin main.
add_library(msk_fusion_node fusion_node.cpp fusion_wire.cpp)
target_include_directories(msk_fusion_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msk_fusion_node PUBLIC msk::fusion msk::bus msk::model_bus msk::runtime PRIVATE msk_warnings)

# msk-fusion's options, for its main and for programs that run the node in their own process.
find_package(CLI11 REQUIRED)
add_library(msk_fusion_flags fusion_flags.cpp)
target_link_libraries(msk_fusion_flags PUBLIC msk_fusion_node CLI11::CLI11 PRIVATE msk::io msk::scaling_inputs msk_warnings)

add_executable(msk-fusion ../main.cpp ../ik_outputs.cpp)
target_link_libraries(msk-fusion PRIVATE msk_fusion_flags msk_fusion_node msk::io msk::cli msk::runtime msk_warnings)
msk_program(msk-fusion)
