# Host tools (not RT): command-line programs around the library for checking and scripting.

# concerto-kin CHAIN_FILE|--robot NAME q1 ... qn: flange pose and geometric Jacobian of a chain.
add_executable(concerto-kin concerto_kin.cpp)
target_link_libraries(concerto-kin PRIVATE concerto::concerto concerto_robots concerto_warnings)
install(TARGETS concerto-kin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
