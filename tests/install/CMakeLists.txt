# find_package(concerto) works: install this build into a scratch prefix, then configure
# and build a tiny consumer project against the installed package.
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer-build)
add_test(NAME install.find_package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${prefix}
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCONSUMER_BUILD=${consumer_build}
                 -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR} -DSANITIZE=${CONCERTO_SANITIZE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
