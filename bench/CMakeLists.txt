# The benchmark program: ratios measured in one run (see bench/README.md). Not a test.
file(GLOB BULBFARM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(BULBFARM_BENCH_SOURCES)
  add_executable(bulbfarm_bench ${BULBFARM_BENCH_SOURCES})
  target_link_libraries(bulbfarm_bench PRIVATE bulbfarm_renderer)
endif()
# What each EXR compression and pass selection costs (docs/farm.md, "Output options"); its own program.
add_executable(bulbfarm_bench_output ${CMAKE_CURRENT_SOURCE_DIR}/output/bench_output.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output/output_floor.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/flags.cpp)
target_link_libraries(bulbfarm_bench_output PRIVATE bulbfarm_renderer PkgConfig::OCIO PkgConfig::OPENEXR)
# The PNG's display tables against the exact OCIO processor on the main job's frames (docs/performance.md).
add_executable(bulbfarm_bench_display_lut ${CMAKE_CURRENT_SOURCE_DIR}/output/bench_display_lut.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output/output_floor.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/flags.cpp)
target_link_libraries(bulbfarm_bench_display_lut PRIVATE bulbfarm_renderer PkgConfig::OCIO PkgConfig::OPENEXR)
# find-zoom on random scenes of the render fuzzer's generator (docs/zooms.md).
add_executable(bulbfarm_bench_find_zoom ${CMAKE_CURRENT_SOURCE_DIR}/zoom/bench_find_zoom.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/flags.cpp)
target_link_libraries(bulbfarm_bench_find_zoom PRIVATE bulbfarm_renderer bulbfarm_fuzz_inputs)
