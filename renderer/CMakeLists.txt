# bulbfarm_renderer: scene description, timelines, the kernels (one source, every SIMD width), images.
# Sources are globbed per module folder so that a new formula or module is one new file.
file(GLOB BULBFARM_RENDERER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp)

add_library(bulbfarm_renderer STATIC ${BULBFARM_RENDERER_SOURCES})
target_include_directories(bulbfarm_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bulbfarm_renderer
  PUBLIC nlohmann_json::nlohmann_json hwy::hwy
  PRIVATE PkgConfig::OCIO PkgConfig::OPENEXR PkgConfig::PNG PkgConfig::CRYPTO embree TBB::tbb Threads::Threads)
target_compile_definitions(bulbfarm_renderer PUBLIC
  BULBFARM_VERSION="${PROJECT_VERSION}"
  BULBFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The commit goes into every frame's build fingerprint (taken at configure time; "unknown" outside git).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
  OUTPUT_VARIABLE BULBFARM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR NOT BULBFARM_GIT_COMMIT)
  set(BULBFARM_GIT_COMMIT unknown)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/build_info.cpp
  PROPERTIES COMPILE_DEFINITIONS "BULBFARM_GIT_COMMIT=\"${BULBFARM_GIT_COMMIT}\"")
# The kernels must never compute a float expression in double behind our back (scalar vs SIMD identity).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/render/kernel_dispatch.cpp
  PROPERTIES COMPILE_OPTIONS "-Werror=double-promotion")
