# Estimates from raw signals (include/concerto/sensing/).
# The iiwa flange wrench from external joint torques: known wrenches recovered through
# tau = J' W away from singularities, tare, low-pass closed form, bounded near a
# singularity, non-finite input, no heap.
concerto_add_test(concerto_sensing_flange_wrench_estimator_test flange_wrench_estimator_test.cpp)
target_link_libraries(concerto_sensing_flange_wrench_estimator_test PRIVATE concerto_allocation_counter)
# The wrench the skills read (WrenchCompensator): a 2 kg payload removed through 50
# orientations below 1e-9, a 10 % wrong mass leaving its predicted residual, a known TCP
# wrench recovered, the robot's own load compensation not removed twice, the tare, the
# whole cell moved rigidly (distances, frames, Jacobians, wrench), no heap.
concerto_add_test(concerto_sensing_wrench_compensator_test wrench_compensator_test.cpp)
target_link_libraries(concerto_sensing_wrench_compensator_test PRIVATE concerto_allocation_counter)
