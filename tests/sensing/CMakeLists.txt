# Estimates from raw signals (include/concerto/sensing/).
# The iiwa flange wrench from external joint torques: known wrenches recovered through
# tau = J' W away from singularities, tare, low-pass closed form, bounded near a
# singularity, non-finite input, no heap.
concerto_add_test(concerto_sensing_flange_wrench_estimator_test flange_wrench_estimator_test.cpp)
target_link_libraries(concerto_sensing_flange_wrench_estimator_test PRIVATE concerto_allocation_counter)
