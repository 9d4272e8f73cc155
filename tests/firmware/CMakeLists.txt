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
      -Wall -Wextra -Wpedantic -Wshadow -Werror
      -I${PROJECT_SOURCE_DIR}/include -I${PROJECT_SOURCE_DIR}/board -I${CMAKE_CURRENT_BINARY_DIR}/generated)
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
