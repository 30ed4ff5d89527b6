# Every dependency comes from a Debian 12 package (scripts/setup.sh installs them).
# OpenImageIO and OpenColorIO through pkg-config: their CMake config files do not work as Debian 12 ships
# them. The product links OpenEXR, libpng, OpenColorIO and libcrypto directly. OpenImageIO pulls ~250
# shared libraries into a process, so only bulbfarm-compare and bulbfarm-report link it, and the tests (an
# independent reader to check our files with); the bulbfarm executable and its workers never load it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(CRYPTO REQUIRED IMPORTED_TARGET libcrypto)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(hwy REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
if(BULBFARM_TESTS)
  find_package(GTest REQUIRED)
endif()
