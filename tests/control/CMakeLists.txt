# The controller cycle: motion, input faults and solver failures with their safe ramp,
# the latched fault and its reset, the flange speed limit, the tracking bound, allocation.
concerto_add_test(concerto_control_controller_test controller_test.cpp)
target_link_libraries(concerto_control_controller_test PRIVATE concerto_allocation_counter)
# One cycle time: the profiles' timing at 1, 2 and 4 ms, the fault limits as times.
concerto_add_test(concerto_control_cycle_time_test cycle_time_test.cpp)
# The control-point rule: skills acting on a point other than their robot's wrench reference
# keep the controller from starting (check_configuration()).
concerto_add_test(concerto_control_control_point_rule_test control_point_rule_test.cpp)
