# The patient model: types, the built-in phantom, forward kinematics, and the model's
# parts on the bus (publisher and assembler).
file(GLOB MSK_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_model ${MSK_MODEL_SOURCES})
add_library(msk::model ALIAS msk_model)
target_include_directories(msk_model PUBLIC include PRIVATE src)
target_link_libraries(msk_model PUBLIC msk::geometry msk::bus PRIVATE msk_warnings)
