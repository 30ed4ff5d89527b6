# The chaos driver (chaos.cpp): the real bulbfarm interrupted at random moments. One program, two uses:
# ctest runs it short with a fresh seed each time, scripts/chaos.sh runs it long and prints the figure.
add_executable(bulbfarm_chaos chaos.cpp)
target_link_libraries(bulbfarm_chaos PRIVATE bulbfarm_test_support)  # bulbfarm itself is run
add_dependencies(bulbfarm_chaos bulbfarm)
add_test(NAME Chaos.InterruptedJobEndsWithTheCleanRunsHashes COMMAND bulbfarm_chaos --count 8)
set_tests_properties(Chaos.InterruptedJobEndsWithTheCleanRunsHashes PROPERTIES TIMEOUT 600 COST 35)
