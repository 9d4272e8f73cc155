# The dual-arm controller's integration test and a subset of the unit tests cross-built for
# aarch64 Linux (cmake/aarch64-linux-gnu.cmake) and run under qemu-aarch64, with GoogleTest
# built from Debian's sources (/usr/src/googletest: Debian ships no cross libgtest).
# The subset keeps compile + run within the CI budget on 2 cores: tests/board/assembly_test
# (the cell end to end), tests/control (the cycle, the hand-off, the ring), tests/fsm.
cmake_minimum_required(VERSION 3.22)
project(concerto_aarch64_tests LANGUAGES CXX)
enable_testing()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
option(CONCERTO_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (on in CI)" OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -DNDEBUG")  # no -g: a quarter less compile time

get_filename_component(root ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)
set(GOOGLETEST_SOURCE_DIR /usr/src/googletest CACHE PATH "GoogleTest's sources (Debian package googletest)")
find_path(CONCERTO_EIGEN_DIR Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)
find_package(Threads REQUIRED)

# GoogleTest and GoogleMock for the target, from source.
set(gtest_dir ${GOOGLETEST_SOURCE_DIR}/googletest)
set(gmock_dir ${GOOGLETEST_SOURCE_DIR}/googlemock)
add_library(aarch64_gtest STATIC ${gtest_dir}/src/gtest-all.cc ${gmock_dir}/src/gmock-all.cc ${gtest_dir}/src/gtest_main.cc)
target_include_directories(aarch64_gtest SYSTEM PUBLIC ${gtest_dir}/include ${gmock_dir}/include)
target_include_directories(aarch64_gtest PRIVATE ${gtest_dir} ${gmock_dir})
target_link_libraries(aarch64_gtest PUBLIC Threads::Threads)

add_library(aarch64_support INTERFACE)
target_include_directories(aarch64_support INTERFACE ${root}/include ${root}/board ${root}/board/robots/include ${root}/tests)
target_include_directories(aarch64_support SYSTEM INTERFACE ${CONCERTO_EIGEN_DIR})
target_compile_options(aarch64_support INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                         $<$<BOOL:${CONCERTO_WARNINGS_AS_ERRORS}>:-Werror>)
target_compile_definitions(aarch64_support INTERFACE CONCERTO_SHARED_DIR="${root}/../shared")
target_link_libraries(aarch64_support INTERFACE aarch64_gtest)

add_library(aarch64_allocation_counter OBJECT ${root}/tests/support/allocation_counter.cpp)
target_link_libraries(aarch64_allocation_counter PRIVATE aarch64_support)

# One test binary per suite; CTest runs each whole binary under the emulator.
function(aarch64_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:aarch64_allocation_counter>)
  target_link_libraries(${name} PRIVATE aarch64_support)
  add_test(NAME aarch64.${name} COMMAND ${name})
endfunction()

aarch64_test(board_assembly_test ${root}/tests/board/assembly_test.cpp ${root}/board/cell/dual_arm_cell.cpp
             ${root}/board/sim/assembly_arm.cpp ${root}/board/apps/assembly_recorder.cpp
             ${root}/board/apps/assembly_simulation.cpp)
# The assembly's four runs take most of the emulated time: two halves, one per core.
set_tests_properties(aarch64.board_assembly_test PROPERTIES DISABLED TRUE)
add_test(NAME aarch64.board_assembly_test.seeds_1_2
         COMMAND board_assembly_test --gtest_filter=Seeds/Assembly.*/0:Seeds/Assembly.*/1)
add_test(NAME aarch64.board_assembly_test.seed_3_and_undisturbed
         COMMAND board_assembly_test --gtest_filter=Seeds/Assembly.*/2:AssemblyWithoutDisturbance.*)
aarch64_test(control_controller_test ${root}/tests/control/controller_test.cpp)
aarch64_test(core_parameter_handoff_test ${root}/tests/core/parameter_handoff_test.cpp)
aarch64_test(core_spsc_ring_test ${root}/tests/core/spsc_ring_test.cpp)
aarch64_test(fsm_state_machine_test ${root}/tests/fsm/state_machine_test.cpp)
