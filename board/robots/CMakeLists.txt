# concerto::robots: the shipped robots as constexpr data (SerialChain tables), the KUKA LBR
# iiwa 14 R820 and the KUKA LWR4+. Header-only; included as "concerto/robots/<robot>.hpp",
# in-tree from include/ here and installed under <includedir>/concerto/robots, the same
# spelling (so the README's example compiles both ways).
add_library(concerto_robots INTERFACE)
add_library(concerto::robots ALIAS concerto_robots)
set_target_properties(concerto_robots PROPERTIES EXPORT_NAME robots)
target_include_directories(concerto_robots INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(concerto_robots INTERFACE concerto_core)
install(TARGETS concerto_robots EXPORT concertoTargets)
install(DIRECTORY include/concerto/robots DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/concerto)
