# The bulbfarm executable: a thin command-line front end over the two libraries.
file(GLOB BULBFARM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(bulbfarm ${BULBFARM_APP_SOURCES})
target_link_libraries(bulbfarm PRIVATE bulbfarm_renderer bulbfarm_farm CLI11::CLI11)
# `bulbfarm compare` execs bulbfarm-compare from the same directory: build them together.
add_dependencies(bulbfarm bulbfarm-compare)
