# bulbfarm_report: the job as an HTML page (`bulbfarm report`, and the refreshes `bulbfarm run` starts).
# Its thumbnails are OpenImageIO's filtered resampling, so, like the comparison, it lives in its own
# executable, bulbfarm-report, beside bulbfarm, which execs it: render workers never load OIIO.
add_library(bulbfarm_report STATIC html.cpp plot.cpp thumbnail.cpp job_report.cpp)
# (compare's JUnit XML uses html.h's escaping too.)
target_include_directories(bulbfarm_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bulbfarm_report PUBLIC bulbfarm_farm PkgConfig::OIIO PRIVATE Threads::Threads)

add_executable(bulbfarm-report main.cpp)
target_link_libraries(bulbfarm-report PRIVATE bulbfarm_report CLI11::CLI11)
set_target_properties(bulbfarm-report PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
