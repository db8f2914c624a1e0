# Deployment files (proto/msk/deploy.proto, protobuf text format): read, validated with errors
# naming the line, and the start order. No DDS: the launcher links the bus, this does not.
find_package(Protobuf REQUIRED)
set(MSK_DEPLOY_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${MSK_DEPLOY_PROTO_OUT}/msk/deploy.pb.cc ${MSK_DEPLOY_PROTO_OUT}/msk/deploy.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MSK_DEPLOY_PROTO_OUT}
  COMMAND protobuf::protoc --cpp_out ${MSK_DEPLOY_PROTO_OUT} -I ${PROJECT_SOURCE_DIR}/proto
          ${PROJECT_SOURCE_DIR}/proto/msk/deploy.proto
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/msk/deploy.proto
  COMMENT "protoc msk/deploy.proto"
  VERBATIM)
add_library(msk_deploy_proto STATIC ${MSK_DEPLOY_PROTO_OUT}/msk/deploy.pb.cc)
target_include_directories(msk_deploy_proto PUBLIC ${MSK_DEPLOY_PROTO_OUT})
target_link_libraries(msk_deploy_proto PUBLIC protobuf::libprotobuf)
set_target_properties(msk_deploy_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(msk_deploy src/read.cpp src/validate.cpp src/programs.cpp src/systemd.cpp)
add_library(msk::deploy ALIAS msk_deploy)
target_include_directories(msk_deploy PUBLIC include PRIVATE src)
target_link_libraries(msk_deploy PRIVATE msk_deploy_proto msk::prototext msk_warnings)
