# SocketCAN transports and the CANopen CiA 301 / 402 master (port/socketcan/), over the
# in-process bus and a socketpair; the real-kernel (vcan under QEMU) test is separate.

# Error frames decoded from constructed frames: bus-off, passive, warning, restart, counters.
concerto_add_test(can_error_frame_test can_error_frame_test.cpp)
target_link_libraries(can_error_frame_test PRIVATE concerto_socketcan)

# The in-process bus: broadcast, fixed queues and overflow, injected send failures and frames.
concerto_add_test(can_in_process_bus_test can_in_process_bus_test.cpp)
target_link_libraries(can_in_process_bus_test PRIVATE concerto_socketcan_sim)

# SocketCanTransport: clear errors without a CAN kernel or interface; the recvmmsg/sendmmsg
# paths over a socketpair (layout, batching, malformed messages, a full queue never blocks).
concerto_add_test(can_socketcan_transport_test can_socketcan_transport_test.cpp)
target_link_libraries(can_socketcan_transport_test PRIVATE concerto_socketcan)

# CiA 301 pieces on constructed frames: NMT, EMCY, SDO client (aborts, timeout), heartbeat
# consumer, PDO encoding, and the configuration check (7 drives at 1 kHz on one bus rejected).
concerto_add_test(can_canopen_protocol_test can_canopen_protocol_test.cpp)
target_link_libraries(can_canopen_protocol_test PRIVATE concerto_socketcan)

# CiA 402: the statusword table, every transition 1-16 on the simulated drive over the bus,
# the master-side state machine (enable, disable, quick stop, fault reset, timeout).
concerto_add_test(can_cia402_test can_cia402_test.cpp)
target_link_libraries(can_cia402_test PRIVATE concerto_socketcan_sim)

# The master with three simulated drives: start-up, enable -> cyclic position -> disable with
# positions tracked, fault paths (SDO abort / timeout, boot timeout, heartbeat loss, bus-off,
# ENOBUFS, malformed frames, EMCY and drive fault), allocation-free cycle.
concerto_add_test(can_master_test can_master_test.cpp)
target_link_libraries(can_master_test PRIVATE concerto_socketcan_sim concerto_allocation_counter)

# is_standard_data: identifiers beyond 11 bits without the EFF flag are not CANopen frames.
concerto_add_test(can_standard_id_test can_standard_id_test.cpp)
target_link_libraries(can_standard_id_test PRIVATE concerto_socketcan_sim)

# The real-kernel test: a QEMU (TCG) guest with Debian's kernel and vcan0, the master and a
# simulated drive across it, candump's trace checked on the host (label qemu; see qemu/).
add_subdirectory(qemu)

# Cyclic synchronous velocity (mode 9) and torque (mode 10) end to end with simulated drives.
concerto_add_test(can_cyclic_modes_test can_cyclic_modes_test.cpp)
target_link_libraries(can_cyclic_modes_test PRIVATE concerto_socketcan_sim)
