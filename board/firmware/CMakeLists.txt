# The Cortex-M7 firmware images (issue 8; scripts/firmware builds and checks them), a project of its own built with
# cmake/arm-none-eabi.cmake: the arm application (arm_application.cpp, also built for the
# host by tests/firmware) linked for QEMU's mps2-an500 and for an STM32H743.
cmake_minimum_required(VERSION 3.22)
project(concerto_firmware LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
option(CONCERTO_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (on in CI)" OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# As the host builds (RelWithDebInfo): -O2 and no asserts, whose newlib handler (fprintf,
# abort) has no place in a cycle.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

get_filename_component(concerto_root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
find_path(CONCERTO_EIGEN_DIR Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)

# The application, compiled once for both boards. -fstack-usage and -fcallgraph-info=su
# give the per-function frames and the call graph tools/stack_budget.py sums; no FMA
# contraction, as on the host reference, so both compute the same roundings.
add_library(concerto_m7_application OBJECT arm_application.cpp m7/firmware_main.cpp m7/startup.cpp m7/semihosting.cpp)
target_include_directories(concerto_m7_application PRIVATE ${concerto_root}/include ${concerto_root}/board ${concerto_root}/board/robots/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/m7 ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(concerto_m7_application SYSTEM PRIVATE ${CONCERTO_EIGEN_DIR})
target_compile_options(concerto_m7_application PRIVATE -ffp-contract=off -fstack-usage -fcallgraph-info=su
                       -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${CONCERTO_WARNINGS_AS_ERRORS}>:-Werror>)
target_include_directories(concerto_m7_application PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# One image per board: the linker script is the only difference.
function(concerto_m7_image name script)
  add_executable(${name} $<TARGET_OBJECTS:concerto_m7_application>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS
                        "${CMAKE_CURRENT_SOURCE_DIR}/m7/${script};${CMAKE_CURRENT_SOURCE_DIR}/m7/sections.ld")
  target_link_options(${name} PRIVATE -L${CMAKE_CURRENT_SOURCE_DIR}/m7 -T${script} -u _printf_float
                      -Wl,-Map=${name}.map -Wl,--print-memory-usage)
  add_custom_command(TARGET ${name} POST_BUILD COMMAND ${CMAKE_SIZE} -A $<TARGET_FILE:${name}> > ${name}.size.txt)
endfunction()
concerto_m7_image(concerto_firmware_mps2_an500 mps2_an500.ld)
concerto_m7_image(concerto_firmware_stm32h743 stm32h743.ld)

# ---- checks (CTest in this build tree; scripts/firmware runs them) -------------------------
enable_testing()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(tools ${CMAKE_CURRENT_SOURCE_DIR}/tools)
set(qemu_image $<TARGET_FILE:concerto_firmware_mps2_an500>)
set(firmware_output ${CMAKE_CURRENT_BINARY_DIR}/scenario_qemu.txt)
set(host_output ${CMAKE_CURRENT_BINARY_DIR}/scenario_host.txt)
# The host build of the same scenario (tests/firmware builds it in the host tree).
set(CONCERTO_FIRMWARE_HOST_SCENARIO "" CACHE FILEPATH "the host build of the firmware scenario (concerto_firmware_scenario_host)")

foreach(image concerto_firmware_mps2_an500 concerto_firmware_stm32h743)
  add_test(NAME firmware.m7_memory_budget.${image}
           COMMAND ${Python3_EXECUTABLE} ${tools}/memory_budget.py $<TARGET_FILE:${image}> --size ${CMAKE_SIZE})
endforeach()
add_test(NAME firmware.m7_stack_budget
         COMMAND ${Python3_EXECUTABLE} ${tools}/stack_budget.py --elf ${qemu_image} --ci-dir ${CMAKE_CURRENT_BINARY_DIR}
                 --entry SysTick_Handler --budget 16384)

find_program(CONCERTO_QEMU_SYSTEM_ARM qemu-system-arm)
if(CONCERTO_QEMU_SYSTEM_ARM)
  # The mps2-an500 FPGA image's Cortex-M7 (QEMU models it with the double-precision FPv5);
  # semihosting for the console and the exit code; no UART, no monitor.
  add_test(NAME firmware.m7_qemu_scenario
           COMMAND ${Python3_EXECUTABLE} ${tools}/run_to_file.py --out ${firmware_output} --timeout 240
                   --expect "^fpu mvfr0 0x[0-9a-f]+ double precision yes$" --expect "^scenario PASSED" --
                   ${CONCERTO_QEMU_SYSTEM_ARM} -M mps2-an500 -cpu cortex-m7 -nographic -monitor none -serial none
                   -semihosting-config enable=on,target=native -kernel ${qemu_image})
  set_tests_properties(firmware.m7_qemu_scenario PROPERTIES FIXTURES_SETUP m7_run)
  # The painted high-water mark of the run against the static bound and the budget.
  add_test(NAME firmware.m7_stack_painted
           COMMAND ${CMAKE_COMMAND} -DOUTPUT=${firmware_output} -DPYTHON=${Python3_EXECUTABLE} -DTOOLS=${tools}
                   -DELF=${qemu_image} -DCI_DIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/stack_painted.cmake)
  set_tests_properties(firmware.m7_stack_painted PROPERTIES FIXTURES_REQUIRED m7_run)
  if(CONCERTO_FIRMWARE_HOST_SCENARIO)
    add_test(NAME firmware.m7_host_scenario
             COMMAND ${Python3_EXECUTABLE} ${tools}/run_to_file.py --out ${host_output} -- ${CONCERTO_FIRMWARE_HOST_SCENARIO})
    set_tests_properties(firmware.m7_host_scenario PROPERTIES FIXTURES_SETUP host_run)
    add_test(NAME firmware.m7_qemu_matches_host
             COMMAND ${Python3_EXECUTABLE} ${tools}/compare_scenario.py ${host_output} ${firmware_output} --tol 1e-9)
    set_tests_properties(firmware.m7_qemu_matches_host PROPERTIES FIXTURES_REQUIRED "m7_run;host_run")
  else()
    add_test(NAME firmware.m7_qemu_matches_host
             COMMAND ${CMAKE_COMMAND} -E echo "skipped: configure with -DCONCERTO_FIRMWARE_HOST_SCENARIO=<host build>")
    set_tests_properties(firmware.m7_qemu_matches_host PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
  endif()
else()
  add_test(NAME firmware.m7_qemu_scenario
           COMMAND ${CMAKE_COMMAND} -E echo "skipped: qemu-system-arm not found (Debian package qemu-system-arm)")
  set_tests_properties(firmware.m7_qemu_scenario PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
endif()
