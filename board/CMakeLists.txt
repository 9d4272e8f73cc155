# Complete targets: robot descriptions (data), applications and host tools.
add_library(concerto_robots INTERFACE)
add_library(concerto::robots ALIAS concerto_robots)
target_include_directories(concerto_robots INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(concerto_robots INTERFACE concerto_core)

add_subdirectory(tools)
