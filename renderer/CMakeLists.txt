# bulbfarm_renderer: scene description, timelines, the kernels (one source, every SIMD width), images.
# Sources are globbed per module folder so that a new formula or module is one new file.
file(GLOB BULBFARM_RENDERER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/shapes/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/proxies/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/zoom/*.cpp)

# The commit goes into every frame's build fingerprint. A generated source, refreshed at every build and
# rewritten only when the commit changes (see cmake/GitCommit.cmake).
set(BULBFARM_GIT_COMMIT_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(bulbfarm_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${BULBFARM_GIT_COMMIT_SOURCE}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${BULBFARM_GIT_COMMIT_SOURCE}
  COMMENT "Reading the git commit for the build fingerprint"
  VERBATIM)

add_library(bulbfarm_renderer STATIC ${BULBFARM_RENDERER_SOURCES} ${BULBFARM_GIT_COMMIT_SOURCE})
add_dependencies(bulbfarm_renderer bulbfarm_git_commit)
target_include_directories(bulbfarm_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bulbfarm_renderer
  PUBLIC nlohmann_json::nlohmann_json hwy::hwy
  PRIVATE PkgConfig::OCIO PkgConfig::OPENEXR PkgConfig::PNG PkgConfig::CRYPTO embree TBB::tbb Threads::Threads)
target_compile_definitions(bulbfarm_renderer PUBLIC
  BULBFARM_VERSION="${PROJECT_VERSION}"
  BULBFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The kernels must never compute a float expression in double behind our back (scalar vs SIMD identity).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/render/kernel_dispatch.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/render/fractal_dispatch.cpp
  PROPERTIES COMPILE_OPTIONS "-Werror=double-promotion")
