# The fuzzers' inputs and entry points, linked by the ctest replays in every build; with BULBFARM_FUZZ (clang)
# also the libFuzzer executables.
add_library(bulbfarm_fuzz_inputs STATIC random_scene.cpp render_input.cpp)
target_link_libraries(bulbfarm_fuzz_inputs PUBLIC bulbfarm_timeline bulbfarm_image)

if(BULBFARM_FUZZ)
  add_executable(fuzz_render fuzz_render.cpp)
  target_link_libraries(fuzz_render PRIVATE bulbfarm_fuzz_inputs)
  target_link_options(fuzz_render PRIVATE -fsanitize=fuzzer)
endif()
