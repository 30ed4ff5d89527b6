# bulbfarm_compare: frame regression comparison, the one library that links OpenImageIO (issue 15's HTML
# report will use it too). It lives in its own executable, bulbfarm-compare, placed beside bulbfarm, which
# execs it for `bulbfarm compare`: linked into bulbfarm, OIIO's shared libraries would load into every
# render worker (docs/regression.md).
add_library(bulbfarm_compare STATIC compare.cpp image_compare.cpp report.cpp)
target_include_directories(bulbfarm_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bulbfarm_compare PUBLIC bulbfarm_farm PkgConfig::OIIO PRIVATE bulbfarm_report Threads::Threads)

add_executable(bulbfarm-compare main.cpp)
target_link_libraries(bulbfarm-compare PRIVATE bulbfarm_compare CLI11::CLI11)
set_target_properties(bulbfarm-compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
