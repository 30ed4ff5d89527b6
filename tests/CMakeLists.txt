# Unit and integration tests. Each test_*.cpp is one executable registered with ctest; the CLI tests run
# the real bulbfarm binary (its path comes in as BULBFARM_EXE).
include(GoogleTest)
file(GLOB BULBFARM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# The helpers every test shares (support/test_support.h), compiled once.
add_library(bulbfarm_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
target_link_libraries(bulbfarm_test_support PUBLIC bulbfarm_base)
target_compile_definitions(bulbfarm_test_support PUBLIC
  BULBFARM_EXE="$<TARGET_FILE:bulbfarm>"
  BULBFARM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
foreach(src ${BULBFARM_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bulbfarm_farm bulbfarm_zoom bulbfarm_benchmarks bulbfarm_test_support
                                        GTest::gtest_main)
  add_dependencies(${name} bulbfarm)
  # Labelled by executable, so that a run can leave one out (the sanitizer run skips test_slurm).
  # COST (seconds, measured): ctest -j starts the long tests first, so that on a clean clone, which has
  # no timings of its own yet, a minute-long test does not start last and run on alone.
  set(cost 1)
  if(name STREQUAL "test_slurm")
    set(cost 60)
  elseif(name MATCHES "^test_(proxies|output_options)$")
    set(cost 20)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900 LABELS ${name} COST ${cost})
endforeach()
# OpenImageIO is an independent reader for checking our files (the product does not link it); OCIO and
# OpenEXR are called directly by the image tests too.
target_link_libraries(test_image_io PRIVATE PkgConfig::OIIO PkgConfig::OCIO PkgConfig::OPENEXR)
target_link_libraries(test_display_lut PRIVATE PkgConfig::OCIO)
target_link_libraries(test_fuzz_render PRIVATE bulbfarm_fuzz_inputs)
target_link_libraries(test_proxies PRIVATE bulbfarm_fuzz_inputs)
add_subdirectory(chaos)
# The comparison is the one part of the product on OpenImageIO; its tests write their images with it.
target_link_libraries(test_compare PRIVATE bulbfarm_compare PkgConfig::OIIO)
# The job report: its units link the report library (OpenImageIO); the rest runs the real binaries.
target_link_libraries(test_report PRIVATE bulbfarm_report)
# The report in a real browser: headless Chromium through chromedriver's WebDriver API (Python's standard
# library only), from file://. Labelled like the executables, so a run can leave it out.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME test_report_browser
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_report_browser.py
                 $<TARGET_FILE:bulbfarm> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(test_report_browser PROPERTIES TIMEOUT 300 LABELS test_report_browser COST 25)
target_link_libraries(test_output_options PRIVATE PkgConfig::OIIO)
# The formula library against Mandelbulber2 itself (the Debian package, headless): each shared formula and
# two hybrids, imported from one .fract and drawn by both; silhouettes' intersection over union >= 0.97.
add_test(NAME test_mandelbulber2_match
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/mandelbulber2-match.py --check
                 --bulbfarm $<TARGET_FILE:bulbfarm>)
set_tests_properties(test_mandelbulber2_match PROPERTIES TIMEOUT 600 LABELS test_mandelbulber2_match COST 65)
# docs/scene-reference.md is generated from the schema and the formula library: it fails when the file is stale
# (or edited by hand), when a schema field is missing from it, or when the schema's defaults are not the parser's.
add_test(NAME test_scene_reference
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gen-scene-reference.py --check
                 --bulbfarm $<TARGET_FILE:bulbfarm>)
set_tests_properties(test_scene_reference PROPERTIES TIMEOUT 120 LABELS test_scene_reference COST 16)
# The layers (cmake/Layers.cmake): no include of the tree runs up a layer, and the check does catch one.
add_test(NAME test_layers
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers.py
                 --layers ${PROJECT_BINARY_DIR}/layers.json --root ${PROJECT_SOURCE_DIR})
add_test(NAME test_layers_refuse_an_upward_include
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers.py
                 --layers ${PROJECT_BINARY_DIR}/layers.json --root ${PROJECT_SOURCE_DIR}
                 --also renderer/shapes/fractal.cpp:renderer/render/renderer.h)
set_tests_properties(test_layers_refuse_an_upward_include PROPERTIES WILL_FAIL TRUE
  FAIL_REGULAR_EXPRESSION "none up a layer")
set_tests_properties(test_layers test_layers_refuse_an_upward_include PROPERTIES LABELS test_layers)
# The Python module (python/) with pytest, against the CLI of the same build: one ctest entry per file, so
# that they run in parallel with the rest.
if(BULBFARM_PYTHON)
  foreach(file frames jobs)
    add_test(NAME test_python_${file}
             COMMAND ${BULBFARM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${file}.py)
    set(labels test_python)
    if(file STREQUAL "jobs")
      list(APPEND labels test_slurm)  # one of its tests starts a private Slurm cluster
    endif()
    set_tests_properties(test_python_${file} PROPERTIES TIMEOUT 300 LABELS "${labels}" COST 20
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BULBFARM_EXE=$<TARGET_FILE:bulbfarm>")
  endforeach()
endif()
