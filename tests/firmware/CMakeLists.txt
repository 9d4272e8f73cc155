# Firmware from day one: every core header compiles without exceptions and RTTI, on the
# host (built and run) and for a Cortex-M7 with double-precision FPU (compiled).
file(GLOB_RECURSE concerto_core_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/concerto/*.hpp)
list(FILTER concerto_core_headers EXCLUDE REGEX "^concerto/io/")  # file formats: not RT, not firmware
set(concerto_all_headers_content "// Generated: every core header of concerto.\n")
foreach(h IN LISTS concerto_core_headers)
  string(APPEND concerto_all_headers_content "#include \"${h}\"\n")
endforeach()
set(concerto_all_headers ${CMAKE_CURRENT_BINARY_DIR}/generated/concerto_all_core_headers.hpp)
file(GENERATE OUTPUT ${concerto_all_headers} CONTENT "${concerto_all_headers_content}")

set(concerto_firmware_flags -fno-exceptions -fno-rtti)

add_executable(firmware_probe_host firmware_probe.cpp firmware_probe_main.cpp)
target_include_directories(firmware_probe_host PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_options(firmware_probe_host PRIVATE ${concerto_firmware_flags})
target_link_libraries(firmware_probe_host PRIVATE concerto_core concerto_robots concerto_warnings)
add_test(NAME firmware.host_no_exceptions_no_rtti COMMAND firmware_probe_host)

find_program(CONCERTO_ARM_CXX arm-none-eabi-g++)
get_target_property(concerto_eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
if(CONCERTO_ARM_CXX)
  set(arm_flags -std=c++20 -O2 -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb ${concerto_firmware_flags}
      -Wall -Wextra -Wpedantic -Wshadow $<$<BOOL:${CONCERTO_WARNINGS_AS_ERRORS}>:-Werror>
      -I${PROJECT_SOURCE_DIR}/include -I${PROJECT_SOURCE_DIR}/board -I${PROJECT_SOURCE_DIR}/board/robots/include
      -I${CMAKE_CURRENT_BINARY_DIR}/generated)
  foreach(dir IN LISTS concerto_eigen_dirs)
    list(APPEND arm_flags -isystem ${dir})
  endforeach()
  add_test(NAME firmware.cortex_m7_compile
           COMMAND ${CONCERTO_ARM_CXX} ${arm_flags} -c ${CMAKE_CURRENT_SOURCE_DIR}/firmware_probe.cpp
                   -o ${CMAKE_CURRENT_BINARY_DIR}/firmware_probe_cortex_m7.o)
else()
  add_test(NAME firmware.cortex_m7_compile
           COMMAND ${CMAKE_COMMAND} -E echo "arm-none-eabi-g++ not found: install gcc-arm-none-eabi and libstdc++-arm-none-eabi-newlib (scripts/setup does)")
  set_tests_properties(firmware.cortex_m7_compile PROPERTIES SKIP_REGULAR_EXPRESSION "not found")
endif()

# The Cortex-M7 firmware's scenario (board/firmware/arm_application.cpp) built for the host,
# with the firmware's floating-point settings (no FMA contraction): its own checks here, and
# the reference printout board/firmware's QEMU test compares the image's with
# (scripts/firmware).
add_executable(concerto_firmware_scenario_host ${PROJECT_SOURCE_DIR}/board/firmware/arm_application.cpp
                                               ${PROJECT_SOURCE_DIR}/board/firmware/host/host_main.cpp)
target_compile_options(concerto_firmware_scenario_host PRIVATE ${concerto_firmware_flags} -ffp-contract=off)
target_link_libraries(concerto_firmware_scenario_host PRIVATE concerto_core concerto_robots concerto_warnings)
target_include_directories(concerto_firmware_scenario_host PRIVATE ${PROJECT_SOURCE_DIR}/board)  # "firmware/..."
add_test(NAME firmware.scenario_host COMMAND concerto_firmware_scenario_host)
set_tests_properties(firmware.scenario_host PROPERTIES PASS_REGULAR_EXPRESSION "scenario PASSED")
