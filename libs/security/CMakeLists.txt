# DDS Security material (OMG DDS Security 1.1, the builtin plugins): certificates and keys,
# S/MIME-signed governance and permissions documents, and the checks a participant's files
# must pass before a vendor is given them. OpenSSL only; no DDS.
find_package(OpenSSL REQUIRED)
find_package(tinyxml2 REQUIRED)
file(GLOB MSK_SECURITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_security ${MSK_SECURITY_SOURCES})
add_library(msk::security ALIAS msk_security)
target_include_directories(msk_security PUBLIC include PRIVATE src)
target_link_libraries(msk_security PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2 msk_warnings)
