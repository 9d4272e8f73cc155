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

# concerto_add_test(NAME source...): one GoogleTest binary, its tests registered with CTest.
function(concerto_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE concerto_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(kinematics)
add_subdirectory(expr)
add_subdirectory(alloc)
add_subdirectory(compile_fail)
add_subdirectory(firmware)
add_subdirectory(install)
add_subdirectory(port)
if(CONCERTO_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(fuzz)  # libFuzzer needs clang; runs under the sanitizers
endif()
add_subdirectory(qp)
add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(task)
add_subdirectory(skill)
add_subdirectory(fsm)
add_subdirectory(board)
add_subdirectory(control)
