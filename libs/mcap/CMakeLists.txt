# MCAP recordings (https://mcap.dev/spec): a crash-safe chunked writer, a hostile-input safe
# linear scan and indexed reader, and recovery of files that were not closed. Written here:
# no MCAP library is packaged for Debian 12.
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
file(GLOB MSK_MCAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_mcap ${MSK_MCAP_SOURCES})
add_library(msk::mcap ALIAS msk_mcap)
target_include_directories(msk_mcap PUBLIC include PRIVATE src)
target_link_libraries(msk_mcap PRIVATE ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4 msk_warnings)
