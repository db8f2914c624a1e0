# The bus: one C++ API over Cyclone DDS and Fast DDS, plus the generated wire types.
add_library(msk_bus
  src/participant.cpp
  src/qos.cpp
  src/signal.cpp
  src/untyped.cpp
  src/vendor.cpp
  ${MSK_WIRE_GEN_DIR}/wire/wire_types.cpp)
add_library(msk::bus ALIAS msk_bus)
add_dependencies(msk_bus msk_wire_gen)
target_include_directories(msk_bus PUBLIC include PRIVATE src)
target_link_libraries(msk_bus PUBLIC Threads::Threads msk::security msk::wire PRIVATE msk_warnings)

if(MSK_WITH_CYCLONE)
  # Generated C is compiled in its own object library so our warnings do not apply to it.
  add_library(msk_wire_cyclone_gen OBJECT ${MSK_CYCLONE_GEN_SOURCES})
  target_include_directories(msk_wire_cyclone_gen PRIVATE ${MSK_WIRE_GEN_DIR}/cyclone)
  target_link_libraries(msk_wire_cyclone_gen PRIVATE CycloneDDS::ddsc)
  target_compile_options(msk_wire_cyclone_gen PRIVATE -w)
  add_dependencies(msk_wire_cyclone_gen msk_wire_gen)
  set_target_properties(msk_wire_cyclone_gen PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(msk_bus PRIVATE
    src/cyclone/check.cpp src/cyclone/endpoints.cpp src/cyclone/participant.cpp
    ${MSK_WIRE_GEN_DIR}/wire/wire_cyclone.cpp $<TARGET_OBJECTS:msk_wire_cyclone_gen>)
  set_source_files_properties(${MSK_WIRE_GEN_DIR}/wire/wire_cyclone.cpp PROPERTIES
    INCLUDE_DIRECTORIES ${MSK_WIRE_GEN_DIR}/cyclone)
  target_link_libraries(msk_bus PRIVATE CycloneDDS::ddsc)
  target_compile_definitions(msk_bus PRIVATE MSK_BUS_WITH_CYCLONE)
else()
  target_sources(msk_bus PRIVATE ${MSK_WIRE_GEN_DIR}/wire/wire_null_cyclone.cpp)
endif()

if(MSK_WITH_FASTDDS)
  add_library(msk_wire_fastdds_gen OBJECT ${MSK_FASTDDS_GEN_SOURCES})
  target_include_directories(msk_wire_fastdds_gen PRIVATE ${MSK_WIRE_GEN_DIR}/fastdds)
  target_link_libraries(msk_wire_fastdds_gen PRIVATE fastrtps fastcdr)
  target_compile_options(msk_wire_fastdds_gen PRIVATE -w)
  add_dependencies(msk_wire_fastdds_gen msk_wire_gen)
  set_target_properties(msk_wire_fastdds_gen PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(msk_bus PRIVATE
    src/fastdds/check.cpp src/fastdds/endpoints.cpp src/fastdds/participant.cpp src/fastdds/raw_type.cpp
    src/fastdds/reader.cpp
    ${MSK_WIRE_GEN_DIR}/wire/wire_fastdds.cpp $<TARGET_OBJECTS:msk_wire_fastdds_gen>)
  set_source_files_properties(${MSK_WIRE_GEN_DIR}/wire/wire_fastdds.cpp PROPERTIES
    INCLUDE_DIRECTORIES ${MSK_WIRE_GEN_DIR}/fastdds
    COMPILE_OPTIONS -Wno-unused-parameter)
  target_link_libraries(msk_bus PRIVATE fastrtps fastcdr)
  target_compile_definitions(msk_bus PRIVATE MSK_BUS_WITH_FASTDDS)
else()
  target_sources(msk_bus PRIVATE ${MSK_WIRE_GEN_DIR}/wire/wire_null_fastdds.cpp)
endif()

# Fast DDS 2.9.1 itself trips ASan's new-delete-type-mismatch when a DataReader is deleted
# (the RTPSReader destructor frees a block StatisticsReaderImpl allocated); that check is
# turned off by default in every binary linking the bus under ASan (the fuzz build is one).
# Nothing else is.
if(MSK_FUZZ OR MSK_SANITIZE MATCHES "address")
  # An interface source, so each program compiles it in: in the static archive nothing would
  # pull it over the ASan runtime's own weak default.
  target_sources(msk_bus INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src/asan_defaults.cpp)
endif()
