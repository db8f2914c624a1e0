# File formats of the field: meshes (VTK, VTP, STL, OBJ, PLY, OFF, PVD), OpenSim .osim and
# .mot/.sto, NMSBuilder .nms, TRC and C3D. Readers are hostile-input safe: every error
# names the file and the line or byte offset.
find_package(ZLIB REQUIRED)
find_package(tinyxml2 REQUIRED)
file(GLOB MSK_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_io ${MSK_IO_SOURCES})
add_library(msk::io ALIAS msk_io)
target_include_directories(msk_io PUBLIC include PRIVATE src)
target_link_libraries(msk_io PUBLIC msk::geometry PRIVATE ZLIB::ZLIB tinyxml2::tinyxml2 msk_warnings)
