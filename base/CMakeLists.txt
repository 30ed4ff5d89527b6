# The base layer, below everything: errors and exit codes, JSON with source positions, SHA-1, temporary
# paths, markup escaping, the version and commit, and the command-line front end every executable shares.

# The commit goes into every frame's build fingerprint. A generated source, refreshed at every build and
# rewritten only when the commit changes (see cmake/GitCommit.cmake).
set(BULBFARM_GIT_COMMIT_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(bulbfarm_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${BULBFARM_GIT_COMMIT_SOURCE}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${BULBFARM_GIT_COMMIT_SOURCE}
  COMMENT "Reading the git commit for the build fingerprint"
  VERBATIM)

bulbfarm_layer(bulbfarm_base DIR base
  PUBLIC_LIBS nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE_LIBS PkgConfig::CRYPTO
  EXTRA_SOURCES ${BULBFARM_GIT_COMMIT_SOURCE})
add_dependencies(bulbfarm_base bulbfarm_git_commit)
target_compile_definitions(bulbfarm_base PUBLIC
  BULBFARM_VERSION="${PROJECT_VERSION}"
  BULBFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
