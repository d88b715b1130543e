# cpack -G DEB (in build/): two Debian packages from the install components,
#   twip_VERSION_ARCH.deb        the command, the Python module, helper scripts, models, docs
#   libtwip-dev_VERSION_ARCH.deb the static library, headers, CMake package and pkg-config file
# VERSION is twip --version's (read at cpack time from the generated version source, so a
# rebuild after a commit packages the new one). docs/packaging.md.
set(CPACK_PACKAGE_NAME twip)
set(CPACK_PACKAGE_VENDOR "the twip authors")
set(CPACK_PACKAGE_CONTACT "the twip authors <twip@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "two-wheeled inverted pendulum research framework (models, control design, simulation)")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME twip)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libtwip-dev)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
# Shared-library dependencies of bin/twip and the Python extension from dpkg-shlibdeps;
# the interpreter and modules the helper scripts and the Python module import, by hand.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS
    "python3 (>= 3.11), python3 (<< 3.12), python3-numpy, python3-matplotlib, python3-pil")
# libtwip.a is static: a program linking it needs every library it links, and the headers'
# own includes (Eigen, nlohmann/json, yaml-cpp).
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "libeigen3-dev (>= 3.3), nlohmann-json3-dev (>= 3), libyaml-cpp-dev, libsimbody-dev, \
libboost-dev, libslicot-dev, liblapack-dev, libblas-dev, gfortran, libmujoco-dev, libmatio-dev, \
zlib1g-dev, g++ (>= 4:12)")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "twip command (twip run, simulate, design, margins, ...) and the Python module twip")
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "twip C++ library: static library, headers, CMake package twip::twip, pkg-config twip")
set(CPACK_PROJECT_CONFIG_FILE ${PROJECT_BINARY_DIR}/twip_cpack_version.cmake)
file(WRITE ${PROJECT_BINARY_DIR}/twip_cpack_version.cmake
     "file(STRINGS \"${TWIP_VERSION_SOURCE}\" _line REGEX \"return \\\"\")\n"
     "string(REGEX REPLACE \".*return \\\"([^\\\"]*)\\\".*\" \"\\\\1\" CPACK_PACKAGE_VERSION \"\${_line}\")\n")
set(CPACK_PACKAGE_VERSION ${TWIP_FULL_VERSION})
include(CPack)
