# The bulbfarm executable: a thin command-line front end over the farm, the zoom finder and the benchmark.
file(GLOB BULBFARM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(bulbfarm ${BULBFARM_APP_SOURCES})
target_link_libraries(bulbfarm PRIVATE bulbfarm_farm bulbfarm_zoom bulbfarm_benchmarks)
set_property(GLOBAL APPEND PROPERTY BULBFARM_LAYERS "bulbfarm|app|bulbfarm_farm,bulbfarm_zoom,bulbfarm_benchmarks")
# `bulbfarm compare` and `bulbfarm report` exec bulbfarm-compare and bulbfarm-report from the same
# directory (and `run` starts bulbfarm-report): build them together.
add_dependencies(bulbfarm bulbfarm-compare bulbfarm-report)
