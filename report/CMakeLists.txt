# bulbfarm_report: the job as an HTML page (`bulbfarm report`, and the refreshes `bulbfarm run` starts).
# Its thumbnails are OpenImageIO's filtered resampling, so, like the comparison, it lives in its own
# executable, bulbfarm-report, beside bulbfarm, which execs it: render workers never load OIIO.
bulbfarm_layer(bulbfarm_report DIR report LAYERS bulbfarm_farm PUBLIC_LIBS PkgConfig::OIIO
  PRIVATE_LIBS Threads::Threads)

add_executable(bulbfarm-report main.cpp)
target_link_libraries(bulbfarm-report PRIVATE bulbfarm_report)
set_target_properties(bulbfarm-report PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
