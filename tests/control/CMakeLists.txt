# Controller pieces: the lock-free ring the trace records leave the cycle through.
concerto_add_test(concerto_control_spsc_ring_test THREADED spsc_ring_test.cpp)
target_link_libraries(concerto_control_spsc_ring_test PRIVATE concerto_allocation_counter)
# The controller cycle: motion, input faults and solver failures with their safe ramp,
# the latched fault and its reset, the flange speed limit, the tracking bound, allocation.
concerto_add_test(concerto_control_controller_test controller_test.cpp)
target_link_libraries(concerto_control_controller_test PRIVATE concerto_allocation_counter)
# The lock-free parameter hand-off between a non-RT writer and the cycle, on two threads.
concerto_add_test(concerto_control_parameter_handoff_test THREADED parameter_handoff_test.cpp)
target_link_libraries(concerto_control_parameter_handoff_test PRIVATE concerto_allocation_counter Threads::Threads)
