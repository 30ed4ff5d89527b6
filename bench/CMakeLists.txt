# The benchmarks: ratios measured in one run (see bench/README.md), never tests.
# runner/ is `bulbfarm bench` and bulbfarm_bench: the still's figures against their targets, the FMA
# ceiling, and the proxies' figures. Always built: the bulbfarm executable links it.
bulbfarm_layer(bulbfarm_benchmarks DIR bench/runner LAYERS bulbfarm_timeline bulbfarm_image
  PRIVATE_LIBS embree TBB::tbb Threads::Threads)

if(NOT BULBFARM_BENCH)
  return()
endif()
add_executable(bulbfarm_bench ${CMAKE_CURRENT_SOURCE_DIR}/bulbfarm_bench.cpp)
target_link_libraries(bulbfarm_bench PRIVATE bulbfarm_benchmarks)
# What each EXR compression and pass selection costs (docs/farm.md, "Output options"); its own program.
add_executable(bulbfarm_bench_output ${CMAKE_CURRENT_SOURCE_DIR}/output/bench_output.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output/output_floor.cpp)
target_link_libraries(bulbfarm_bench_output PRIVATE bulbfarm_timeline bulbfarm_image
  PkgConfig::OCIO PkgConfig::OPENEXR)
# The PNG's display tables against the exact OCIO processor on the main job's frames (docs/performance.md).
add_executable(bulbfarm_bench_display_lut ${CMAKE_CURRENT_SOURCE_DIR}/output/bench_display_lut.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output/output_floor.cpp)
target_link_libraries(bulbfarm_bench_display_lut PRIVATE bulbfarm_timeline bulbfarm_image
  PkgConfig::OCIO PkgConfig::OPENEXR)
# find-zoom on random scenes of the render fuzzer's generator (docs/zooms.md).
add_executable(bulbfarm_bench_find_zoom ${CMAKE_CURRENT_SOURCE_DIR}/zoom/bench_find_zoom.cpp)
target_link_libraries(bulbfarm_bench_find_zoom PRIVATE bulbfarm_zoom bulbfarm_fuzz_inputs)
# A frame inside the bulb ("interior": true) against the main job's float frames (docs/interior.md).
add_executable(bulbfarm_bench_interior ${CMAKE_CURRENT_SOURCE_DIR}/interior/bench_interior.cpp)
target_link_libraries(bulbfarm_bench_interior PRIVATE bulbfarm_timeline)
# Mixed precision against double on the main job's deep frames, and a DE evaluation's cost in each
# (docs/performance.md, "Mixed precision").
add_executable(bulbfarm_bench_mixed ${CMAKE_CURRENT_SOURCE_DIR}/precision/bench_mixed.cpp)
target_link_libraries(bulbfarm_bench_mixed PRIVATE bulbfarm_timeline bulbfarm_image)
