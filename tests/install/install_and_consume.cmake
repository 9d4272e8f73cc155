# Installs the build tree BUILD_DIR into PREFIX, builds CONSUMER_SOURCE against it and runs
# each of its programs (PROGRAMS).
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
file(REMOVE_RECURSE ${PREFIX} ${CONSUMER_BUILD})
set(flags "")
if(SANITIZE)  # the installed library was built with the sanitizers: the consumer links their runtime
  set(flags "-fsanitize=address,undefined")
endif()
run_step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
run_step(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${CONSUMER_BUILD} -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX}
         -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${flags}")
run_step(${CMAKE_COMMAND} --build ${CONSUMER_BUILD})
foreach(program IN LISTS PROGRAMS)
  run_step(${CONSUMER_BUILD}/${program})
endforeach()
message(STATUS "consumer built against ${PREFIX} and ran: ${PROGRAMS}")
