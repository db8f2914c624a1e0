# msk-security: the DDS Security material of a deployment (CAs, one identity per service
# instance, governance, per-service permissions from the programs' topic table). The library
# msk_deploy_security is what the tool and the tests share; it links no DDS.
add_library(msk_deploy_security src/material.cpp src/identities.cpp)
add_library(msk::deploy_security ALIAS msk_deploy_security)
target_include_directories(msk_deploy_security PUBLIC include)
target_link_libraries(msk_deploy_security PUBLIC msk::deploy msk::security PRIVATE msk_warnings)

add_executable(msk-security main.cpp)
target_link_libraries(msk-security PRIVATE msk::deploy_security msk_warnings)
msk_program(msk-security)
