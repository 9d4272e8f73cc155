# Expression core: every node's value, Jacobian and time derivative against independent
# computations and central finite differences; column sets; the SO(3) helpers.
concerto_add_test(concerto_expr_scalar_ops_test scalar_ops_test.cpp)
concerto_add_test(concerto_expr_vector_ops_test vector_ops_test.cpp)
concerto_add_test(concerto_expr_rotation_ops_test rotation_ops_test.cpp)
concerto_add_test(concerto_expr_frame_ops_test frame_ops_test.cpp)
concerto_add_test(concerto_expr_orientation_difference_test orientation_difference_test.cpp)
concerto_add_test(concerto_expr_robot_frames_test robot_frames_test.cpp)
concerto_add_test(concerto_expr_columns_test columns_test.cpp)
