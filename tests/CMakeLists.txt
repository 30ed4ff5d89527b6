# Unit and integration tests. Each test_*.cpp is one executable registered with ctest; the CLI tests run
# the real bulbfarm binary (its path comes in as BULBFARM_EXE).
include(GoogleTest)
file(GLOB BULBFARM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${BULBFARM_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_link_libraries(${name} PRIVATE bulbfarm_renderer bulbfarm_farm GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    BULBFARM_EXE="$<TARGET_FILE:bulbfarm>"
    BULBFARM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_dependencies(${name} bulbfarm)
  # Labelled by executable, so that a run can leave one out (the sanitizer run skips test_slurm).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900 LABELS ${name})
endforeach()
# OpenImageIO is an independent reader for checking our files (the product does not link it); OCIO and
# OpenEXR are called directly by the image tests too.
target_link_libraries(test_image_io PRIVATE PkgConfig::OIIO PkgConfig::OCIO PkgConfig::OPENEXR)
target_link_libraries(test_fuzz_render PRIVATE bulbfarm_fuzz_inputs)
add_subdirectory(chaos)
# The comparison is the one part of the product on OpenImageIO; its tests write their images with it.
target_link_libraries(test_compare PRIVATE bulbfarm_compare PkgConfig::OIIO)
target_link_libraries(test_output_options PRIVATE PkgConfig::OIIO)
