# The package as users take it. Each check runs in under a minute (every CI build runs them).
set(consumer_programs concerto_consumer concerto_consumer_robot concerto_consumer_fri concerto_consumer_can)

# find_package(concerto): install this build into a scratch prefix, then configure, build and
# run a consumer project (consumer/) with a program per exported target group: concerto::
# concerto, concerto::robots, concerto::fri + fri_sim, concerto::socketcan + socketcan_sim.
add_test(NAME install.find_package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer-build "-DPROGRAMS=${consumer_programs}"
                 -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR} -DSANITIZE=${CONCERTO_SANITIZE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)

# add_subdirectory(concerto): a consumer project (subdirectory_consumer/) that builds the
# source tree with its defaults below a top-level project (tests, bench, board off) and with
# GTest, benchmark and KDL unfindable, then the same programs.
add_test(NAME install.add_subdirectory_consumer
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/subdirectory_consumer
                 -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/subdirectory-consumer-build "-DPROGRAMS=${consumer_programs}"
                 -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/subdirectory_consume.cmake)
set_tests_properties(install.find_package_consumer install.add_subdirectory_consumer PROPERTIES TIMEOUT 120)

# The examples (examples/, each its own find_package(concerto) project) against the installed
# package: each installs this build into its own scratch prefix (the tests may run in
# parallel), configures and builds the example there and runs it; the example asserts its
# outcome (contact, force held within 1 N, no fallback), so its exit code is the test's.
# urdf_arm needs concerto::urdf, built where urdfdom and yaml-cpp are found.
set(examples press_and_hold)
if(TARGET concerto_urdf)
  list(APPEND examples urdf_arm)
endif()
foreach(example IN LISTS examples)
  add_test(NAME install.example.${example}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix-${example}
                   -DCONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/examples/${example}
                   -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/example-${example}-build -DPROGRAMS=${example}
                   -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR} -DSANITIZE=${CONCERTO_SANITIZE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
  set_tests_properties(install.example.${example} PROPERTIES TIMEOUT 120)
endforeach()

# The production port libraries hold no simulation: `nm -C` over each archive finds no symbol
# of the simulated controllers, arm, drive, faulty link or in-process bus; the same check on
# each sim library must find them (so a pattern that matches nothing cannot pass).
foreach(check IN ITEMS "concerto_fri none" "concerto_socketcan none" "concerto_fri_sim some" "concerto_socketcan_sim some")
  string(REPLACE " " ";" check "${check}")
  list(GET check 0 library)
  list(GET check 1 expect)
  add_test(NAME install.sim_symbols.${library}
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DARCHIVE=$<TARGET_FILE:${library}> -DEXPECT=${expect}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_symbols_in_archive.cmake)
endforeach()

# The README's "Use concerto in your project" quotes the examples verbatim (each block after a
# `<!-- snippet: PATH -->` line is in PATH), so what it shows is what the tests above build.
add_test(NAME install.readme_snippets
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DMIN_SNIPPETS=4
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_snippets.cmake)
