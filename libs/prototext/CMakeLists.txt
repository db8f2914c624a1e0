# Protobuf text format read with the first error's line, for the product's text files of
# data with a schema (atlas manifests, deployment files).
find_package(Protobuf REQUIRED)
add_library(msk_prototext src/parse.cpp)
add_library(msk::prototext ALIAS msk_prototext)
target_include_directories(msk_prototext PUBLIC include)
target_link_libraries(msk_prototext PUBLIC protobuf::libprotobuf PRIVATE msk_warnings)
set_target_properties(msk_prototext PROPERTIES POSITION_INDEPENDENT_CODE ON)
