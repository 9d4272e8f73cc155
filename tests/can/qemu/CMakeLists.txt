# The real-kernel CAN test of issue 7: a QEMU (TCG) guest booting Debian's kernel with vcan,
# can-dev, can and can-raw, running the static vcan_guest (master + simulated drive on two
# CAN_RAW sockets) while candump records vcan0; can_vcan_qemu_test boots it (through
# run_vcan_guest.sh) and checks the trace and the guest's exit statuses.

# The guest binary is static (the initramfs has no libc for it) and never sanitized (the
# sanitizer runtimes do not link statically): the port's sources are compiled into it with
# the sanitizer flags of a CONCERTO_SANITIZE build turned off, rather than linking the
# (then sanitized) concerto_socketcan and concerto_socketcan_sim.
set(vcan_guest_port_sources "")
foreach(port_library concerto_socketcan concerto_socketcan_sim)
  get_target_property(sources ${port_library} SOURCES)
  get_target_property(dir ${port_library} SOURCE_DIR)
  list(TRANSFORM sources PREPEND ${dir}/)
  list(APPEND vcan_guest_port_sources ${sources})
endforeach()
add_executable(vcan_guest vcan_guest.cpp ${vcan_guest_port_sources})
target_include_directories(vcan_guest PRIVATE ${PROJECT_SOURCE_DIR}/port ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vcan_guest PRIVATE concerto_core concerto_warnings)
target_link_options(vcan_guest PRIVATE -static)
if(CONCERTO_SANITIZE)
  target_compile_options(vcan_guest PRIVATE -fno-sanitize=all)
  target_link_options(vcan_guest PRIVATE -fno-sanitize=all)
endif()

# The host side: boots the guest once and asserts on what it did. One CTest test (not one
# per TEST, which would boot the guest once each); reported as skipped (exactly why in the
# output) only where QEMU cannot run at all. Label qemu; about 30 s when the kernel package
# is cached in the build directory, plus its ~70 MB download on the first run.
add_executable(can_vcan_qemu_test can_vcan_qemu_test.cpp)
target_include_directories(can_vcan_qemu_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(can_vcan_qemu_test PRIVATE concerto_test_support GTest::gtest_main)
target_compile_definitions(can_vcan_qemu_test PRIVATE
  CONCERTO_VCAN_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/run_vcan_guest.sh"
  CONCERTO_VCAN_INIT="${CMAKE_CURRENT_SOURCE_DIR}/guest_init.sh"
  CONCERTO_VCAN_GUEST="$<TARGET_FILE:vcan_guest>"
  CONCERTO_VCAN_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
add_dependencies(can_vcan_qemu_test vcan_guest)
add_test(NAME can.qemu_vcan COMMAND can_vcan_qemu_test)
set_tests_properties(can.qemu_vcan PROPERTIES LABELS "qemu;can" TIMEOUT 420
                     SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
