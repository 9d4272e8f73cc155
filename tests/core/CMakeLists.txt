# The floor every layer stands on (include/concerto/core/): SO(3) and frames, the lock-free
# trace ring and parameter hand-off the cycle talks to its non-RT threads through.
find_package(Threads REQUIRED)
concerto_add_test(concerto_core_so3_test so3_test.cpp)
# The lock-free ring the trace records leave the cycle through.
concerto_add_test(concerto_core_spsc_ring_test THREADED spsc_ring_test.cpp)
target_link_libraries(concerto_core_spsc_ring_test PRIVATE concerto_allocation_counter)
# The lock-free parameter hand-off between a non-RT writer and the cycle, on two threads.
concerto_add_test(concerto_core_parameter_handoff_test THREADED parameter_handoff_test.cpp)
target_link_libraries(concerto_core_parameter_handoff_test PRIVATE concerto_allocation_counter Threads::Threads)
