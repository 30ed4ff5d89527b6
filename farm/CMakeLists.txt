# bulbfarm_farm: job directories, the frame scheduler, worker processes, records, assembly into video.
file(GLOB BULBFARM_FARM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bulbfarm_farm STATIC ${BULBFARM_FARM_SOURCES})
target_include_directories(bulbfarm_farm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bulbfarm_farm PUBLIC bulbfarm_renderer PRIVATE Threads::Threads)
