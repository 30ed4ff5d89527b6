# The chaos driver (chaos.cpp): the real bulbfarm interrupted at random moments. One program, two uses:
# ctest runs it short with a fresh seed each time, scripts/chaos.sh runs it long and prints the figure.
add_executable(bulbfarm_chaos chaos.cpp ${PROJECT_SOURCE_DIR}/tests/support/test_support.cpp)
target_link_libraries(bulbfarm_chaos PRIVATE bulbfarm_renderer)  # for its Json type; bulbfarm itself is run
target_compile_definitions(bulbfarm_chaos PRIVATE
  BULBFARM_EXE="$<TARGET_FILE:bulbfarm>"
  BULBFARM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(bulbfarm_chaos bulbfarm)
add_test(NAME Chaos.InterruptedJobEndsWithTheCleanRunsHashes COMMAND bulbfarm_chaos --count 8)
set_tests_properties(Chaos.InterruptedJobEndsWithTheCleanRunsHashes PROPERTIES TIMEOUT 600)
