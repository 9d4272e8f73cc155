# Configures CONSUMER_SOURCE (a project that add_subdirectory()s the concerto source tree
# SOURCE_DIR) into CONSUMER_BUILD with GoogleTest, Google Benchmark and Orocos KDL made
# unfindable, builds it and runs each of its programs (PROGRAMS).
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
file(REMOVE_RECURSE ${CONSUMER_BUILD})
run_step(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${CONSUMER_BUILD} -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX}
         -DCONCERTO_SOURCE_DIR=${SOURCE_DIR} -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON
         -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON -DCMAKE_DISABLE_FIND_PACKAGE_orocos_kdl=ON)
# Only the programs and what they link: the whole tree of a parent project that brings
# concerto in is not the check (and concerto::urdf, where its parsers are found, is not used).
run_step(${CMAKE_COMMAND} --build ${CONSUMER_BUILD} --target ${PROGRAMS})
foreach(program IN LISTS PROGRAMS)
  run_step(${CONSUMER_BUILD}/${program})
endforeach()
message(STATUS "add_subdirectory consumer configured without GTest, benchmark and KDL, built and ran: ${PROGRAMS}")
