# bulbfarm in Python (docs/python.md). The package is python/bulbfarm/; the build puts it together in
# build/python/bulbfarm/: its Python files copied, _bulbfarm (timelines, frames, jobs) and _reports
# (compare and report, which load OpenImageIO's ~250 libraries: imported on first use only). Set-up puts
# build/python on the path of Debian's python3, whose NumPy and pytest it installs.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # not a pyenv or venv interpreter earlier on PATH
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
# The tests' interpreter (tests/CMakeLists.txt runs pytest with it).
set(BULBFARM_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")

set(BULBFARM_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/bulbfarm CACHE INTERNAL "")
foreach(file __init__.py __init__.pyi _errors.py py.typed)
  configure_file(bulbfarm/${file} ${BULBFARM_PYTHON_PACKAGE}/${file} COPYONLY)
endforeach()

# pybind11 would link the modules with LTO: it gains nothing in thin bindings and costs link time.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(_bulbfarm MODULE module.cpp convert.cpp py_timeline.cpp py_render.cpp py_job.cpp)
target_include_directories(_bulbfarm PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_bulbfarm PRIVATE bulbfarm_farm)
# Where the workers, Slurm tasks and the job's page come from when the process is python3.
target_compile_definitions(_bulbfarm PRIVATE BULBFARM_TOOLS_DIR="$<TARGET_FILE_DIR:bulbfarm>")
add_dependencies(_bulbfarm bulbfarm)

pybind11_add_module(_reports MODULE py_reports.cpp convert.cpp)
target_include_directories(_reports PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_reports PRIVATE bulbfarm_compare bulbfarm_report)

set_target_properties(_bulbfarm _reports PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${BULBFARM_PYTHON_PACKAGE})
set_property(GLOBAL APPEND PROPERTY BULBFARM_LAYERS
             "bulbfarm_python|python|bulbfarm_farm,bulbfarm_compare,bulbfarm_report")
