# Task layer: the rows every constraint writes against its control law, monitors, joint
# limits as hard bounds, and whole assembled cycles solved in closed loop, allocation-free.
concerto_add_test(concerto_task_constraint_rows_test constraint_rows_test.cpp)
concerto_add_test(concerto_task_monitor_test monitor_test.cpp)
concerto_add_test(concerto_task_joint_limits_test joint_limits_test.cpp)
concerto_add_test(concerto_task_closed_loop_test closed_loop_test.cpp)
target_link_libraries(concerto_task_closed_loop_test PRIVATE concerto_allocation_counter)
