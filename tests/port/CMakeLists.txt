concerto_add_test(port_types_test port_types_test.cpp)

# KUKA FRI 1.0 (LWR4): every documented offset, sizes and ids, the force/torque reorder.
concerto_add_test(fri_lwr4_codec_test fri_lwr4_codec_test.cpp)
target_link_libraries(fri_lwr4_codec_test PRIVATE concerto_fri)

# The FRI 1.0 client contract: counters, mirror, start without a jump, step and limit guards.
concerto_add_test(fri_lwr4_session_test fri_lwr4_session_test.cpp)
target_link_libraries(fri_lwr4_session_test PRIVATE concerto_fri)

# KUKA Sunrise FRI (iiwa): golden datagrams decoded and re-encoded byte for byte, malformed input rejected with its reason.
concerto_add_test(fri_iiwa_codec_test fri_iiwa_codec_test.cpp)
target_link_libraries(fri_iiwa_codec_test PRIVATE concerto_fri)

# The FRI UDP endpoint on loopback: controller only, replies, timeout, oversized datagrams.
concerto_add_test(fri_udp_endpoint_test THREADED fri_udp_endpoint_test.cpp)
target_link_libraries(fri_udp_endpoint_test PRIVATE concerto_fri)

# A robot answered on arrival: the command carried forward, the overdue check at its bound.
concerto_add_test(fri_reply_on_arrival_test fri_reply_on_arrival_test.cpp)
target_link_libraries(fri_reply_on_arrival_test PRIVATE concerto_fri)

# DualArmLink against controllers played by sockets: every due iiwa message answered in
# order on the controller's phase through a backlog; the controllers' address and port
# pinned at the first valid message, released after the loss silence or in IDLE.
concerto_add_test(fri_dual_arm_link_test fri_dual_arm_link_test.cpp)
target_link_libraries(fri_dual_arm_link_test PRIVATE concerto_fri)

# The Sunrise FRI client contract: the SDK's replies reproduced, counters, multiplier, IDLE,
# mirror, IPO start, step and limit guards, mode fields, stale and malformed input, no heap.
concerto_add_test(fri_iiwa_session_test fri_iiwa_session_test.cpp)
target_link_libraries(fri_iiwa_session_test PRIVATE concerto_fri concerto_allocation_counter)

# The live oracle: protoc (Debian protobuf-compiler) with a .proto written from WIRE.md
# encodes and decodes thousands of seeded random messages both ways against the codec;
# skips, naming protoc, where it is not installed.
concerto_add_test(fri_iiwa_oracle_test fri_iiwa_oracle_test.cpp)
target_link_libraries(fri_iiwa_oracle_test PRIVATE concerto_fri)
target_compile_definitions(fri_iiwa_oracle_test PRIVATE
                           CONCERTO_FRI_ORACLE_PROTO="${CMAKE_CURRENT_SOURCE_DIR}/data/fri_oracle.proto")

# Full Sunrise FRI sessions on loopback against the simulated controller, with loss,
# bursts, duplicates, reordering, garbled datagrams and a stranger; a client written the way
# KUKA's SDK behaves is no violation.
find_package(Threads REQUIRED)
concerto_add_test(fri_iiwa_simulation_test THREADED fri_iiwa_simulation_test.cpp)
target_link_libraries(fri_iiwa_simulation_test PRIVATE concerto_fri_sim Threads::Threads)

# Full FRI 1.0 (LWR4) sessions on loopback against the simulated KRC: the quality ramp,
# command mode, drops and re-entries, with loss, bursts, duplicates, reordering, delay,
# garbled datagrams and a stranger; the KRC's checks shown to catch broken remote sides, and
# a remote side written the way FRILibrary behaves to be no violation.
concerto_add_test(fri_lwr4_simulation_test THREADED fri_lwr4_simulation_test.cpp)
target_link_libraries(fri_lwr4_simulation_test PRIVATE concerto_fri_sim Threads::Threads)

# The concerto-fri tool as a process: golden datagrams decoded field by field and re-encoded
# byte for byte, LWR4 datagrams with the reorder shown, bad input (exit 2), --help, and sim
# against clients in the test process.
if(TARGET concerto-fri)
  concerto_add_test(concerto_fri_tool_test THREADED concerto_fri_tool_test.cpp)
  target_link_libraries(concerto_fri_tool_test PRIVATE concerto_fri Threads::Threads)
  target_compile_definitions(concerto_fri_tool_test PRIVATE CONCERTO_FRI_PATH="$<TARGET_FILE:concerto-fri>")
  add_dependencies(concerto_fri_tool_test concerto-fri)
endif()
