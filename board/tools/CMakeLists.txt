# Host tools (not RT): command-line programs around the library for checking and scripting.

# concerto-kin CHAIN_FILE|--robot NAME q1 ... qn: flange pose and geometric Jacobian of a chain.
add_executable(concerto-kin concerto_kin.cpp)
target_link_libraries(concerto-kin PRIVATE concerto::concerto concerto_robots concerto_warnings)
install(TARGETS concerto-kin RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# concerto-qp [--solution] [--repeat N] FILE...: solves QP files, prints status, objective,
# iterations, violation and median solve time.
add_executable(concerto-qp concerto_qp.cpp)
target_link_libraries(concerto-qp PRIVATE concerto::concerto concerto_warnings)
# Eigen refuses fixed storage above 128 KiB, meant for the stack; the tool's solver (0.66 MB of
# normals) and problem (0.52 MB of A) are on the heap, so the limit is raised to 1 MiB.
target_compile_definitions(concerto-qp PRIVATE EIGEN_STACK_ALLOCATION_LIMIT=1048576)
install(TARGETS concerto-qp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# concerto-fri decode|roundtrip HEX|FILE, concerto-fri sim iiwa|lwr4 [--port P] [--period-ms T]
# [--seconds S]: prints every field of a KUKA FRI datagram (iiwa or LWR4), re-encodes it, or
# runs a simulated robot controller over UDP for manual tests.
add_executable(concerto-fri concerto_fri.cpp)
target_link_libraries(concerto-fri PRIVATE concerto_fri concerto_warnings)
install(TARGETS concerto-fri RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# concerto-urdf FILE --base LINK --tip LINK --chain | --header NAME [--limits FILE.yaml]:
# the serial chain of a URDF as a chain table or a constexpr robot header (where concerto::urdf
# is built, i.e. urdfdom and yaml-cpp are found).
if(TARGET concerto_urdf)
  add_executable(concerto-urdf concerto_urdf.cpp)
  target_link_libraries(concerto-urdf PRIVATE concerto::urdf concerto_warnings)
  install(TARGETS concerto-urdf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
