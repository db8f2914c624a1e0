# What `cmake --install` lays out under a prefix, and the Debian package CPack makes of it
# (`cpack -G DEB` in the build folder: msk_<version>_<arch>.deb):
#   bin/msk-*                          every program (msk_program)
#   share/msk/viewer/www/              the viewer's page (services/viewer)
#   share/msk/atlas/                   the shipped atlas manifests and mappings
#   share/msk/deploy/                  deployment files and vendor configs
# Deployment files name atlas files as ${deploy}/../atlas/..., which holds in the source tree
# and under a prefix alike.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/atlas/ DESTINATION ${CMAKE_INSTALL_DATADIR}/msk/atlas)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/ DESTINATION ${CMAKE_INSTALL_DATADIR}/msk/deploy)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME msk)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "msk pipeline maintainers <msk@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "patient-specific fibre-based muscle modelling pipeline on a DDS bus (Cyclone DDS and Fast DDS)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries the programs link (Cyclone DDS, Fast DDS, protobuf, SuiteSparse, ...)
# become the package's dependencies through dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
