# The recorder: any topics to MCAP files and back onto a domain. The library (msk::recorder)
# holds the recording model (streams, topic selection, split files, snapshot window, reading
# recordings back); node/ puts it on the bus; main.cpp is msk-bag.

# Foxglove's scene types and the plot series (idl/ here, not the wire contract): structs, their
# CDR code and the schema texts, generated like the wire types.
file(GLOB MSK_SCENE_IDL CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl)
set(MSK_SCENE_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${MSK_SCENE_GEN}/scene/types.hpp ${MSK_SCENE_GEN}/scene/cdr.hpp ${MSK_SCENE_GEN}/scene_cdr.cpp
         ${MSK_SCENE_GEN}/scene_idl.cpp
  COMMAND ${Python3_EXECUTABLE} ${MSK_IDLGEN} --out ${MSK_SCENE_GEN} --codec-only scene --namespace msk::scene
          ${MSK_SCENE_IDL}
  DEPENDS ${MSK_IDLGEN} ${MSK_SCENE_IDL}
  COMMENT "Generating the Foxglove scene types"
  VERBATIM)

file(GLOB MSK_RECORDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_recorder ${MSK_RECORDER_SOURCES} ${MSK_SCENE_GEN}/scene_cdr.cpp ${MSK_SCENE_GEN}/scene_idl.cpp)
add_library(msk::recorder ALIAS msk_recorder)
target_include_directories(msk_recorder PUBLIC include PRIVATE src ${MSK_SCENE_GEN})
target_link_libraries(msk_recorder PUBLIC msk::mcap msk::bus PRIVATE msk::wire_cdr msk_warnings)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
