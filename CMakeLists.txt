cmake_minimum_required(VERSION 3.25)
project(bulbfarm VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Pixels must not depend on the compiler's mood: no contraction into FMA, no fast-math.
# The baseline is x86-64-v2 (SSE4.2); AVX2 and AVX-512 kernels come from Highway's dynamic dispatch.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-march=x86-64-v2)
endif()
# Highway 1.0.3: SSSE3 is superseded by SSE4 on every machine we target; skipping it saves compile time.
# The sanitizer build (scripts/test.sh --sanitize) compiles the baseline only: SSE4 vectors and the scalar
# reference run the same kernel templates as AVX2 and AVX-512, which the release build compiles and
# checks bit for bit; the kernels' instantiations for every target are most of a build's time.
set(BULBFARM_SIMD "all" CACHE STRING "SIMD targets of the kernels: all (SSE4, AVX2, AVX-512) or baseline (SSE4)")
set_property(CACHE BULBFARM_SIMD PROPERTY STRINGS all baseline)
if(BULBFARM_SIMD STREQUAL "baseline")
  add_compile_definitions("HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX2|HWY_AVX3)")
elseif(BULBFARM_SIMD STREQUAL "all")
  add_compile_definitions(HWY_DISABLED_TARGETS=HWY_SSSE3)
else()
  message(FATAL_ERROR "BULBFARM_SIMD must be all or baseline, not '${BULBFARM_SIMD}'")
endif()

option(BULBFARM_TESTS "Build the tests" ON)
option(BULBFARM_PYTHON "Build the Python module, build/python/bulbfarm (pybind11; docs/python.md)" ON)
if(BULBFARM_PYTHON)
  # The module is a shared object made of the layers' static libraries, so all code is position
  # independent; without semantic interposition a library's calls of its own functions stay direct (as in
  # an executable), so PIC costs the kernels nothing.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()
option(BULBFARM_BENCH "Build the benchmark" ON)
option(BULBFARM_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; every target gets coverage)" OFF)
# scripts/test.sh --sanitize builds with address,undefined; thread works for the farm (see docs/testing.md).
# Every report aborts the process: a sanitizer finding is never a warning.
set(BULBFARM_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
# Line tables are all a report's stack needs: full debug info (RelWithDebInfo's -g, which this overrides) made
# the objects twice as large and cost 9% of each compile.
if(BULBFARM_SANITIZE)
  add_compile_options(-fsanitize=${BULBFARM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer
                      $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  add_link_options(-fsanitize=${BULBFARM_SANITIZE})
endif()
if(BULBFARM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(cmake/Dependencies.cmake)
include(cmake/Layers.cmake)

# The layers, bottom up (docs/architecture.md); each folder's CMakeLists names the layers it may use.
add_subdirectory(base)
add_subdirectory(renderer)
add_subdirectory(farm)
add_subdirectory(compare)
add_subdirectory(report)
add_subdirectory(bench)
add_subdirectory(app)
add_subdirectory(fuzz)
if(BULBFARM_PYTHON)
  add_subdirectory(python)
endif()
if(BULBFARM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Every build holds the tree's includes against the layers: an include that runs up a layer fails it.
bulbfarm_write_layers()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_custom_target(bulbfarm_check_layers ALL
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers.py
          --layers ${PROJECT_BINARY_DIR}/layers.json --root ${PROJECT_SOURCE_DIR}
  COMMENT "Checking that no include runs up a layer"
  VERBATIM)
