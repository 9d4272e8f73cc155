# Controller pieces: the lock-free ring the trace records leave the cycle through.
concerto_add_test(concerto_control_spsc_ring_test spsc_ring_test.cpp)
target_link_libraries(concerto_control_spsc_ring_test PRIVATE concerto_allocation_counter)
