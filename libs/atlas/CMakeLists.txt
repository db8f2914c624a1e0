# The atlas: the manifest schema (proto/msk/atlas.proto, protobuf text format), the binary
# model bundle, and their conversion to and from the patient model.
find_package(Protobuf REQUIRED)
set(MSK_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${MSK_PROTO_OUT}/msk/atlas.pb.cc ${MSK_PROTO_OUT}/msk/atlas.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MSK_PROTO_OUT}
  COMMAND protobuf::protoc --cpp_out ${MSK_PROTO_OUT} -I ${PROJECT_SOURCE_DIR}/proto ${PROJECT_SOURCE_DIR}/proto/msk/atlas.proto
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/msk/atlas.proto
  COMMENT "protoc msk/atlas.proto"
  VERBATIM)
add_library(msk_atlas_proto STATIC ${MSK_PROTO_OUT}/msk/atlas.pb.cc)
target_include_directories(msk_atlas_proto PUBLIC ${MSK_PROTO_OUT})
target_link_libraries(msk_atlas_proto PUBLIC protobuf::libprotobuf)
set_target_properties(msk_atlas_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB MSK_ATLAS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_atlas ${MSK_ATLAS_SOURCES})
add_library(msk::atlas ALIAS msk_atlas)
target_include_directories(msk_atlas PUBLIC include PRIVATE src)
target_link_libraries(msk_atlas PUBLIC msk::model msk::io PRIVATE msk::kinematics msk_atlas_proto msk::prototext msk_warnings)
