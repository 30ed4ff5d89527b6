# The layers: one CMake library per folder, each naming the layers below it that it may use. A layer's
# code includes only its own headers and those of the layers it depends on, directly or through others;
# scripts/check-layers.py holds every include of the tree against the graph declared here (written to
# build/layers.json), and the build runs it, so an include that runs up a layer fails the build.
#
# bulbfarm_layer(<target> DIR <folder> [LAYERS <lower layers>...] [PUBLIC_LIBS ...] [PRIVATE_LIBS ...]
#                [EXTRA_SOURCES ...])
# The folder's *.cpp are the library's sources (globbed, so a new formula or module is one new file); a
# folder of headers only is an INTERFACE library.

set_property(GLOBAL PROPERTY BULBFARM_LAYERS "")

function(bulbfarm_layer target)
  cmake_parse_arguments(PARSE_ARGV 1 L "" "DIR" "LAYERS;PUBLIC_LIBS;PRIVATE_LIBS;EXTRA_SOURCES")
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${L_DIR}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "/main\\.cpp$")  # a tool's main is its executable's, not the layer's
  list(APPEND sources ${L_EXTRA_SOURCES})
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} PUBLIC ${L_LAYERS} ${L_PUBLIC_LIBS} PRIVATE ${L_PRIVATE_LIBS})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} INTERFACE ${L_LAYERS} ${L_PUBLIC_LIBS} ${L_PRIVATE_LIBS})
  endif()
  string(REPLACE ";" "," deps "${L_LAYERS}")
  set_property(GLOBAL APPEND PROPERTY BULBFARM_LAYERS "${target}|${L_DIR}|${deps}")
endfunction()

# Writes build/layers.json: {"layers": [{"target", "dir", "depends": [...]}, ...]} in declaration order.
function(bulbfarm_write_layers)
  get_property(layers GLOBAL PROPERTY BULBFARM_LAYERS)
  set(entries "")
  foreach(layer IN LISTS layers)
    string(REPLACE "|" ";" parts "${layer}")
    list(GET parts 0 target)
    list(GET parts 1 dir)
    list(LENGTH parts n)
    set(deps "")
    if(n GREATER 2)
      list(GET parts 2 deps)
    endif()
    string(REPLACE "," "\", \"" deps_json "${deps}")
    if(deps_json)
      set(deps_json "\"${deps_json}\"")
    endif()
    list(APPEND entries "    {\"target\": \"${target}\", \"dir\": \"${dir}\", \"depends\": [${deps_json}]}")
  endforeach()
  string(REPLACE ";" ",\n" body "${entries}")
  file(WRITE ${PROJECT_BINARY_DIR}/layers.json "{\"layers\": [\n${body}\n]}\n")
endfunction()
