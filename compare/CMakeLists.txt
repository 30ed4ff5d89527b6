# bulbfarm_compare: frame regression comparison. It links OpenImageIO, so it lives in its own executable,
# bulbfarm-compare, placed beside bulbfarm, which execs it for `bulbfarm compare`: linked into bulbfarm,
# OIIO's shared libraries would load into every render worker (docs/regression.md).
bulbfarm_layer(bulbfarm_compare DIR compare LAYERS bulbfarm_farm PUBLIC_LIBS PkgConfig::OIIO
  PRIVATE_LIBS Threads::Threads)

add_executable(bulbfarm-compare main.cpp)
target_link_libraries(bulbfarm-compare PRIVATE bulbfarm_compare)
set_target_properties(bulbfarm-compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
