# The patient model: types, the built-in phantom, forward kinematics, and its conversion to
# and from the wire types. No DDS: the model on the bus is libs/model_bus.
file(GLOB MSK_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_model ${MSK_MODEL_SOURCES})
add_library(msk::model ALIAS msk_model)
target_include_directories(msk_model PUBLIC include PRIVATE src)
target_link_libraries(msk_model PUBLIC msk::geometry msk::wire PRIVATE msk_warnings)
