# Generates the wire contract from idl/ at build time:
#   - our msk::wire types and vendor adapters (tools/idlgen/msk_idlgen.py)
#   - Cyclone DDS C types (idlc)
#   - Fast DDS C++ types (fastddsgen)
# Nothing generated is committed; everything lands in ${MSK_WIRE_GEN_DIR}.

file(GLOB MSK_IDL_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl)
set(MSK_WIRE_GEN_DIR ${PROJECT_BINARY_DIR}/generated)
set(MSK_IDLGEN ${PROJECT_SOURCE_DIR}/tools/idlgen/msk_idlgen.py)

set(MSK_WIRE_OUTPUTS
  ${MSK_WIRE_GEN_DIR}/wire/wire/types.hpp
  ${MSK_WIRE_GEN_DIR}/wire/wire/type_supports.hpp
  ${MSK_WIRE_GEN_DIR}/wire/wire/testing.hpp
  ${MSK_WIRE_GEN_DIR}/wire/wire/cdr.hpp
  ${MSK_WIRE_GEN_DIR}/wire/wire_cdr.cpp
  ${MSK_WIRE_GEN_DIR}/wire/wire_types.cpp
  ${MSK_WIRE_GEN_DIR}/wire/wire_cyclone.cpp
  ${MSK_WIRE_GEN_DIR}/wire/wire_fastdds.cpp
  ${MSK_WIRE_GEN_DIR}/wire/wire_null_cyclone.cpp
  ${MSK_WIRE_GEN_DIR}/wire/wire_null_fastdds.cpp)
add_custom_command(
  OUTPUT ${MSK_WIRE_OUTPUTS}
  COMMAND ${Python3_EXECUTABLE} ${MSK_IDLGEN} --out ${MSK_WIRE_GEN_DIR}/wire ${MSK_IDL_FILES}
  DEPENDS ${MSK_IDLGEN} ${MSK_IDL_FILES}
  COMMENT "Generating msk::wire types from idl/"
  VERBATIM)

set(MSK_CYCLONE_GEN_SOURCES "")
set(MSK_FASTDDS_GEN_SOURCES "")
set(MSK_FASTDDS_GEN_HEADERS "")
set(MSK_VENDOR_GEN_OUTPUTS "")
foreach(idl ${MSK_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  if(MSK_WITH_CYCLONE)
    set(out ${MSK_WIRE_GEN_DIR}/cyclone)
    add_custom_command(
      OUTPUT ${out}/${stem}.c ${out}/${stem}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
      COMMAND ${MSK_IDLC} -l c -I ${PROJECT_SOURCE_DIR}/idl -o ${out} ${idl}
      DEPENDS ${MSK_IDL_FILES}
      COMMENT "idlc ${stem}.idl"
      VERBATIM)
    list(APPEND MSK_CYCLONE_GEN_SOURCES ${out}/${stem}.c)
    list(APPEND MSK_VENDOR_GEN_OUTPUTS ${out}/${stem}.c ${out}/${stem}.h)
  endif()
  if(MSK_WITH_FASTDDS)
    set(out ${MSK_WIRE_GEN_DIR}/fastdds)
    list(APPEND MSK_FASTDDS_GEN_SOURCES ${out}/${stem}.cxx ${out}/${stem}PubSubTypes.cxx)
    list(APPEND MSK_FASTDDS_GEN_HEADERS ${out}/${stem}.h ${out}/${stem}PubSubTypes.h)
  endif()
endforeach()

# fastddsgen writes the code of every IDL file an input includes as well (common.idl for each
# of the others), so one run per file had parallel runs writing common.cxx at once, and a
# -j2 build once compiled a torn file. One run takes all the files.
if(MSK_WITH_FASTDDS)
  set(out ${MSK_WIRE_GEN_DIR}/fastdds)
  add_custom_command(
    OUTPUT ${MSK_FASTDDS_GEN_SOURCES} ${MSK_FASTDDS_GEN_HEADERS}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${MSK_FASTDDSGEN} -replace -d ${out} -I ${PROJECT_SOURCE_DIR}/idl ${MSK_IDL_FILES}
    DEPENDS ${MSK_IDL_FILES}
    COMMENT "fastddsgen idl/*.idl"
    VERBATIM)
  list(APPEND MSK_VENDOR_GEN_OUTPUTS ${MSK_FASTDDS_GEN_HEADERS})
endif()

# One target that owns all generated files, so anything linking msk::bus compiles after them.
add_custom_target(msk_wire_gen DEPENDS ${MSK_WIRE_OUTPUTS} ${MSK_VENDOR_GEN_OUTPUTS})

# The wire types alone (wire/types.hpp, wire/testing.hpp): plain structs, no bus and no DDS,
# for the libraries that convert to and from them. msk::bus puts them on the wire.
add_library(msk_wire INTERFACE)
add_library(msk::wire ALIAS msk_wire)
target_include_directories(msk_wire INTERFACE ${MSK_WIRE_GEN_DIR}/wire)
add_dependencies(msk_wire msk_wire_gen)
