# GoogleTest suites mirroring include/, plus compile-fail, firmware and install checks.
find_package(GTest REQUIRED)
include(GoogleTest)

get_filename_component(CONCERTO_SHARED_DIR_ABS "${CONCERTO_SHARED_DIR}" ABSOLUTE)
if(NOT EXISTS "${CONCERTO_SHARED_DIR_ABS}/refdata")
  message(STATUS "concerto: CONCERTO_SHARED_DIR=${CONCERTO_SHARED_DIR_ABS} has no refdata/; tests that need it will skip")
endif()

add_library(concerto_test_support INTERFACE)
target_include_directories(concerto_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(concerto_test_support INTERFACE CONCERTO_SHARED_DIR="${CONCERTO_SHARED_DIR_ABS}")
target_link_libraries(concerto_test_support INTERFACE concerto concerto_robots concerto_warnings GTest::gtest GTest::gmock)

# The suites that run threads (the FRI link and endpoint, the simulated controllers, the
# parameter hand-off, the trace ring, the allocation counter across threads) carry the CTest
# label `threaded`, and this target builds exactly them: the set ThreadSanitizer checks
# (./scripts/test --tsan builds it and runs `ctest -L threaded`). A suite joins the set
# where it is registered, with THREADED below.
add_custom_target(concerto_threaded_tests)

# concerto_add_test(NAME [THREADED] source...): one GoogleTest binary, its tests registered
# with CTest; THREADED labels them `threaded` and adds the binary to concerto_threaded_tests.
function(concerto_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "THREADED" "" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE concerto_test_support GTest::gtest_main)
  if(arg_THREADED)
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES LABELS threaded)
    add_dependencies(concerto_threaded_tests ${name})
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(kinematics)
add_subdirectory(sensing)
add_subdirectory(expr)
add_subdirectory(alloc)
add_subdirectory(compile_fail)
add_subdirectory(firmware)
add_subdirectory(install)
add_subdirectory(port)
if(CONCERTO_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(fuzz)  # libFuzzer needs clang; runs under the sanitizers
endif()
if(CONCERTO_SANITIZE_THREAD)
  add_subdirectory(tsan)  # the positive control: a deliberate race ThreadSanitizer must report
endif()
add_subdirectory(qp)
add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(task)
add_subdirectory(skill)
add_subdirectory(fsm)
add_subdirectory(board)
add_subdirectory(control)
add_subdirectory(can)
